# Benchmarks: programs that print figures, never tests.
add_executable(codec_bench codec_bench.cpp)
target_link_libraries(codec_bench PRIVATE morphpack_encoder morphpack_io morphpack_metrics)
target_compile_options(codec_bench PRIVATE ${MORPHPACK_WARNINGS})
# The encoder's PCA against a randomized one on long sequences (docs/long-animations.md).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_executable(pca_study pca_study.cpp)
target_link_libraries(pca_study PRIVATE morphpack_io Eigen3::Eigen)
target_compile_options(pca_study PRIVATE ${MORPHPACK_WARNINGS})
add_executable(decode_sections decode_sections.cpp)
target_link_libraries(decode_sections PRIVATE morphpack_encoder morphpack_io)
target_compile_options(decode_sections PRIVATE ${MORPHPACK_WARNINGS})

# Peer benchmark: peer_tool prepares inputs for gltfpack, Draco and zstd, decodes their
# outputs back to frames in the original vertex order and measures them with the project's
# metrics; bench/run.sh drives it. Needs Draco, meshoptimizer and nlohmann json (scripts/setup.sh).
find_package(draco QUIET CONFIG)
find_package(meshoptimizer QUIET CONFIG)
find_package(nlohmann_json 3 QUIET)
if(TARGET draco::draco AND TARGET meshoptimizer::meshoptimizer AND nlohmann_json_FOUND)
  add_executable(peer_tool peer_tool.cpp)
  target_link_libraries(peer_tool PRIVATE morphpack_encoder morphpack_io morphpack_metrics
    draco::draco meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json)
  target_compile_options(peer_tool PRIVATE ${MORPHPACK_WARNINGS})
else()
  message(WARNING "bench: Draco, meshoptimizer or nlohmann json not found; peer_tool is not built")
endif()
