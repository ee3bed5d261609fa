cmake_minimum_required(VERSION 3.18)
project(morphpack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MORPHPACK_WERROR "Treat warnings as errors" OFF)
option(MORPHPACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MORPHPACK_BUILD_TESTS "Build the tests" ON)
option(MORPHPACK_BUILD_TOOLS "Build the glTF tools (needs tinygltf)" ON)
option(MORPHPACK_FUZZ "Build the libFuzzer targets of fuzz/ (clang; everything instrumented)" OFF)

set(MORPHPACK_WARNINGS -Wall -Wextra -Wshadow=local -Wno-unused-parameter)
if(MORPHPACK_WERROR)
  list(APPEND MORPHPACK_WARNINGS -Werror)
endif()
if(MORPHPACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MORPHPACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MORPHPACK_FUZZ needs clang (configure with CC=clang CXX=clang++)")
  endif()
  list(REMOVE_ITEM MORPHPACK_WARNINGS -Wshadow=local)  # GCC's spelling; clang has no =local
  # Coverage instrumentation and sanitizers for every target; the fuzz targets add libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The version every command prints (--version) and the installed CMake package carries.
add_compile_definitions(MORPHPACK_VERSION="${PROJECT_VERSION}")

include(GNUInstallDirs)
add_subdirectory(lib)
if(MORPHPACK_BUILD_TOOLS)
  add_subdirectory(gltf-tools)
endif()
add_subdirectory(bench)
add_subdirectory(conformance)
if(MORPHPACK_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(MORPHPACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installation: the commands, the libraries with their headers, a CMake package
# (find_package(morphpack): morphpack::decoder, morphpack::encoder) and pkg-config files.
# The Khronos glTF-Validator runner goes to share/morphpack so that the installed
# morphpack-validate finds it without the source tree (docs/install.md).
include(CMakePackageConfigHelpers)
install(DIRECTORY lib/include/morphpack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT morphpackTargets NAMESPACE morphpack:: FILE morphpackTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/morphpack)
configure_package_config_file(cmake/morphpackConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/morphpackConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/morphpack)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/morphpackConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/morphpackConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/morphpackConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/morphpack)
# Relocatable pkg-config files: the prefix is found from the .pc file's own folder, so an
# install with `cmake --install --prefix P` (or a moved prefix) is described correctly.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(MORPHPACK_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  string(REGEX REPLACE "[^/]+" ".." _morphpack_up "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
  set(MORPHPACK_PC_PREFIX "\${pcfiledir}/${_morphpack_up}")
endif()
foreach(_pc morphpack morphpack-encoder)
  configure_file(cmake/${_pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${_pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${_pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
# As .cjs: the runner is CommonJS, and a prefix below a package.json with "type": "module"
# would make node read a .js as an ES module.
install(PROGRAMS tools/validate.js DESTINATION ${CMAKE_INSTALL_DATADIR}/morphpack RENAME validate.cjs)
# The validator package itself, when scripts/setup.sh installed it (tools/node is not in git).
install(DIRECTORY tools/node/node_modules DESTINATION ${CMAKE_INSTALL_DATADIR}/morphpack/node
        OPTIONAL)
