# The codec: meshes, frames and bytes; never glTF.
#
#   morphpack_decoder  the decoder and its C API; depends on nothing but the C++ standard
#                      library, so an engine can link it alone.
#   morphpack_encoder  PCA, decimation, rate control (Eigen); links the decoder's shared
#                      parts so both sides run the very same decimation replay.
#   morphpack_io       OBJ/OFF frame sequences.
#   morphpack_metrics  KG error, maximum error, RMS surface distance (CGAL).

add_library(morphpack_decoder STATIC
  src/common/range_coder.cpp
  src/common/crc32.cpp
  src/common/bitstream.cpp
  src/common/topology.cpp
  src/common/coefficient_coder.cpp
  src/common/basis_coder.cpp
  src/common/connectivity_coder.cpp
  src/common/evaluate.cpp
  src/common/static_coder.cpp
  src/decoder/decoder.cpp
)
target_include_directories(morphpack_decoder PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
set_target_properties(morphpack_decoder PROPERTIES EXPORT_NAME decoder)
target_compile_options(morphpack_decoder PRIVATE ${MORPHPACK_WARNINGS})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(morphpack_encoder STATIC
  src/encoder/pca.cpp
  src/encoder/decimation.cpp
  src/encoder/encoder.cpp
)
target_include_directories(morphpack_encoder PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
# Eigen is header-only and private: an installed encoder needs no Eigen to link.
target_link_libraries(morphpack_encoder PUBLIC morphpack_decoder PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
set_target_properties(morphpack_encoder PROPERTIES EXPORT_NAME encoder)
target_compile_options(morphpack_encoder PRIVATE ${MORPHPACK_WARNINGS})

add_library(morphpack_io STATIC src/io/frame_sequence.cpp src/io/atomic_file.cpp src/io/point_cache.cpp)
target_include_directories(morphpack_io PUBLIC include PRIVATE src)
target_compile_options(morphpack_io PRIVATE ${MORPHPACK_WARNINGS})

find_package(CGAL QUIET)
add_library(morphpack_metrics STATIC src/metrics/metrics.cpp src/metrics/surface_distance.cpp)
target_include_directories(morphpack_metrics PUBLIC include PRIVATE src)
target_compile_options(morphpack_metrics PRIVATE ${MORPHPACK_WARNINGS})
if(CGAL_FOUND)
  target_link_libraries(morphpack_metrics PRIVATE CGAL::CGAL)
  target_compile_definitions(morphpack_metrics PRIVATE MORPHPACK_HAVE_CGAL=1)
endif()
# Draco (Debian: libdraco-dev, config in lib/cmake/draco) for DracoConnectivityBytes.
find_package(draco QUIET CONFIG)
if(draco_FOUND AND TARGET draco::draco)
  target_link_libraries(morphpack_metrics PRIVATE draco::draco)
  target_compile_definitions(morphpack_metrics PRIVATE MORPHPACK_HAVE_DRACO=1)
endif()

install(TARGETS morphpack_decoder morphpack_encoder EXPORT morphpackTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
