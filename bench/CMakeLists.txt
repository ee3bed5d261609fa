# Benchmarks: programs that print figures, never tests.
add_executable(codec_bench codec_bench.cpp)
target_link_libraries(codec_bench PRIVATE morphpack_encoder morphpack_io morphpack_metrics)
target_compile_options(codec_bench PRIVATE ${MORPHPACK_WARNINGS})
