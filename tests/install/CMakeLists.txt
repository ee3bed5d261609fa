# A project outside the tree that uses an installed morphpack through find_package.
cmake_minimum_required(VERSION 3.18)
project(morphpack_consumer LANGUAGES C CXX)
find_package(morphpack 0.1 REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE morphpack::decoder)
# The decoder is a static C++ library: link with the C++ driver.
set_target_properties(consumer PROPERTIES LINKER_LANGUAGE CXX)
