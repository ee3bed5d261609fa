# Conformance: decoder vectors (spec A.13) and the extension validator.
# The coverage analysis of the vectors replays GROUPING and the coarse traversal with the
# library's decoder code, as the decoder runs them; JSON through nlohmann_json.
find_package(nlohmann_json 3 REQUIRED)
add_library(morphpack_conformance STATIC vectors.cpp)
target_include_directories(morphpack_conformance PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(morphpack_conformance PUBLIC morphpack_decoder nlohmann_json::nlohmann_json)
target_compile_options(morphpack_conformance PRIVATE ${MORPHPACK_WARNINGS})

# make_vectors: the encoder's vectors, and streams written section by section from a plan
# (stream_writer.cpp) where the encoder cannot force a decoder path.
add_executable(make_vectors make_vectors.cpp stream_writer.cpp)
target_include_directories(make_vectors PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(make_vectors PRIVATE morphpack_conformance morphpack_encoder morphpack_io morphpack_metrics)
target_compile_options(make_vectors PRIVATE ${MORPHPACK_WARNINGS})

# The extension validator: morphpack-validate and its library (the runner test links
# it). JSON through nlohmann_json; the decoder through its C API only.
find_package(nlohmann_json 3 QUIET)
add_library(morphpack_validate STATIC validate.cpp validate_codes.cpp validate_khronos.cpp)
target_include_directories(morphpack_validate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(morphpack_validate PUBLIC morphpack_decoder)
if(nlohmann_json_FOUND)
  target_link_libraries(morphpack_validate PRIVATE nlohmann_json::nlohmann_json)
endif()
target_compile_definitions(morphpack_validate PRIVATE MORPHPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(morphpack_validate PRIVATE ${MORPHPACK_WARNINGS})

add_executable(morphpack-validate validate_main.cpp)
target_link_libraries(morphpack-validate PRIVATE morphpack_validate)
target_compile_options(morphpack-validate PRIVATE ${MORPHPACK_WARNINGS})
install(TARGETS morphpack-validate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
