# Conformance: decoder vectors (spec A.13); the extension validator comes with issue 4.
add_library(morphpack_conformance STATIC vectors.cpp)
target_include_directories(morphpack_conformance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(morphpack_conformance PUBLIC morphpack_decoder)
target_compile_options(morphpack_conformance PRIVATE ${MORPHPACK_WARNINGS})

add_executable(make_vectors make_vectors.cpp)
target_link_libraries(make_vectors PRIVATE morphpack_conformance morphpack_encoder morphpack_io morphpack_metrics)
target_compile_options(make_vectors PRIVATE ${MORPHPACK_WARNINGS})
