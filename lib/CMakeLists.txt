# The codec: meshes, frames and bytes; never glTF. src/ is laid out by pipeline stage
# (docs/architecture.md): bitstream/, entropy/, decimation/, prediction/, coding/, then the
# decoder/ and encoder/ that drive them. Each codec is an encoder/decoder pair around a shared
# model (*_shared.h, or a header both include); only the decoder halves and the shared models
# go into morphpack_decoder.
#
#   morphpack_decoder  the decoder and its C API (and the C++ DecodeContainer); depends on
#                      nothing but the C++ standard library, so an engine can link it alone.
#   morphpack_encoder  the encoder halves, PCA, decimation search, rate control (Eigen);
#                      links the decoder so both sides run the very same decimation replay.
#   morphpack_io       OBJ/OFF frame sequences, point caches.
#   morphpack_samples  generated sample sequences (linked by morphpack_io).
#   morphpack_metrics  KG error, maximum error, RMS surface distance (CGAL).

# One source per line, no comment inside: scripts/build-wasm.sh reads this list.
add_library(morphpack_decoder STATIC
  src/bitstream/crc32.cpp
  src/bitstream/section_decoder.cpp
  src/entropy/range_decoder.cpp
  src/entropy/static_decoder.cpp
  src/decimation/decimation_mesh.cpp
  src/decimation/coarse_traversal.cpp
  src/prediction/coarse_prediction.cpp
  src/prediction/level_prediction.cpp
  src/coding/coefficient_model.cpp
  src/coding/coefficient_decoder.cpp
  src/coding/basis_decoder.cpp
  src/coding/connectivity_decoder.cpp
  src/coding/grouping_decoder.cpp
  src/coding/coarse_decoder.cpp
  src/coding/level_decoder.cpp
  src/decoder/evaluate.cpp
  src/decoder/decoder.cpp
  src/decoder/mesh_decoder.cpp
)
target_include_directories(morphpack_decoder PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
set_target_properties(morphpack_decoder PROPERTIES EXPORT_NAME decoder)
target_compile_options(morphpack_decoder PRIVATE ${MORPHPACK_WARNINGS})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(morphpack_encoder STATIC
  src/bitstream/section_encoder.cpp
  src/bitstream/container_encoder.cpp
  src/entropy/range_encoder.cpp
  src/entropy/static_encoder.cpp
  src/decimation/decimation_encoder.cpp
  src/coding/coefficient_encoder.cpp
  src/coding/basis_encoder.cpp
  src/coding/connectivity_encoder.cpp
  src/coding/grouping_encoder.cpp
  src/coding/residual_quantizer.cpp
  src/coding/coarse_encoder.cpp
  src/coding/level_encoder.cpp
  src/encoder/validation.cpp
  src/encoder/analysis.cpp
  src/encoder/pca.cpp
  src/encoder/basis_quantization.cpp
  src/encoder/coefficient_sections.cpp
  src/encoder/error_measure.cpp
  src/encoder/rate_control.cpp
  src/encoder/encoder.cpp
)
target_include_directories(morphpack_encoder PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
# Eigen is header-only and private: an installed encoder needs no Eigen to link.
target_link_libraries(morphpack_encoder PUBLIC morphpack_decoder PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
set_target_properties(morphpack_encoder PROPERTIES EXPORT_NAME encoder)
target_compile_options(morphpack_encoder PRIVATE ${MORPHPACK_WARNINGS})

add_library(morphpack_samples STATIC src/samples/sample_sequences.cpp)
target_include_directories(morphpack_samples PUBLIC include PRIVATE src)
target_compile_options(morphpack_samples PRIVATE ${MORPHPACK_WARNINGS})

add_library(morphpack_io STATIC src/io/frame_sequence.cpp src/io/mesh_parser.cpp src/io/atomic_file.cpp src/io/point_cache.cpp)
target_include_directories(morphpack_io PUBLIC include PRIVATE src)
target_compile_options(morphpack_io PRIVATE ${MORPHPACK_WARNINGS})
# The samples were part of io; linking io still gives them.
target_link_libraries(morphpack_io PUBLIC morphpack_samples)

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
