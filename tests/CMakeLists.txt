find_package(GTest REQUIRED)
include(GoogleTest)

# Where the shared test data lives (../shared/data beside the checkout). Tests that need it
# print a skip message naming this path when it is absent.
get_filename_component(MORPHPACK_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

function(morphpack_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MORPHPACK_SHARED_DATA="${MORPHPACK_SHARED_DATA}"
    MORPHPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${MORPHPACK_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# Codec (lib/src: bitstream, entropy, decimation, prediction, coding, decoder, encoder)
morphpack_test(test_codec test_range_coder.cpp test_topology.cpp test_codec_roundtrip.cpp
               test_decoder_robustness.cpp test_connectivity.cpp test_static_coder.cpp)
target_link_libraries(test_codec PRIVATE morphpack_encoder morphpack_io morphpack_metrics)
target_include_directories(test_codec PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)

# Decoder conformance vectors (conformance/vectors, spec A.13)
morphpack_test(test_conformance_vectors test_conformance_vectors.cpp)
target_link_libraries(test_conformance_vectors PRIVATE morphpack_conformance)
# Regenerating the vectors gives the committed bytes, every file (the vectors of versions 1.0 ..
# 1.2 must never change). Release builds only: the encoder's floating point is what the
# committed files were made with; other optimisation levels may round differently.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND TARGET make_vectors)
  add_test(NAME ConformanceVectors.RegeneratingGivesTheCommittedBytes
           COMMAND sh -c "rm -rf \"$1\" && \"$0\" \"$1\" > /dev/null && diff -r \"$1\" \"$2\""
                   $<TARGET_FILE:make_vectors> ${CMAKE_CURRENT_BINARY_DIR}/regenerated_vectors
                   ${PROJECT_SOURCE_DIR}/conformance/vectors)
endif()

# A loader's build: links morphpack_decoder alone (no GoogleTest, no encoder, no Eigen) and
# decodes the committed conformance vectors with only the public headers.
add_executable(test_decoder_only test_decoder_only.cpp)
target_link_libraries(test_decoder_only PRIVATE morphpack_decoder)
target_compile_options(test_decoder_only PRIVATE ${MORPHPACK_WARNINGS})
add_test(NAME DecoderOnly.DecodesContainersAndNamesTheDamagedSection
         COMMAND test_decoder_only ${PROJECT_SOURCE_DIR}/conformance/vectors)

# Frame-sequence I/O and metrics (lib/src/io, lib/src/metrics)
morphpack_test(test_io_metrics test_io.cpp test_point_cache.cpp test_metrics.cpp)
target_link_libraries(test_io_metrics PRIVATE morphpack_io morphpack_metrics)
# Tell the tests whether the metrics library was built with CGAL / Draco (they skip otherwise).
get_target_property(_morphpack_metrics_defs morphpack_metrics COMPILE_DEFINITIONS)
foreach(_def MORPHPACK_HAVE_CGAL=1 MORPHPACK_HAVE_DRACO=1)
  if(_morphpack_metrics_defs AND _def IN_LIST _morphpack_metrics_defs)
    target_compile_definitions(test_io_metrics PRIVATE ${_def})
  endif()
endforeach()

# glTF tools (gltf-tools/): the morphpack program run on real conversions.
if(TARGET morphpack)
  morphpack_test(test_gltf_tools test_gltf_tools.cpp)
  find_package(nlohmann_json 3 QUIET)
  if(nlohmann_json_FOUND)
    target_link_libraries(test_gltf_tools PRIVATE nlohmann_json::nlohmann_json)
  endif()
  target_compile_definitions(test_gltf_tools PRIVATE MORPHPACK_TOOL="$<TARGET_FILE:morphpack>")
  add_dependencies(test_gltf_tools morphpack)
endif()

# fuzz regressions
# Replays every input of fuzz/regressions/<target>/ (inputs that once crashed a fuzz target,
# see fuzz/README.md) through the fuzz targets' entry points, built with the normal compiler
# and without libFuzzer. A build with MORPHPACK_FUZZ=ON gets the same test from fuzz/.
if(NOT MORPHPACK_FUZZ)
  set(_fuzz_dir ${PROJECT_SOURCE_DIR}/fuzz)
  add_executable(fuzz_replay ${_fuzz_dir}/replay/replay_main.cpp ${_fuzz_dir}/replay/replay_container.cpp
                 ${_fuzz_dir}/replay/replay_sections.cpp ${_fuzz_dir}/replay/replay_obj_off.cpp
                 ${_fuzz_dir}/replay/replay_roundtrip.cpp
                 ${_fuzz_dir}/replay/replay_connectivity.cpp)
  target_link_libraries(fuzz_replay PRIVATE morphpack_encoder morphpack_io morphpack_metrics)
  target_include_directories(fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${_fuzz_dir})
  target_compile_options(fuzz_replay PRIVATE ${MORPHPACK_WARNINGS})
  add_test(NAME fuzz_regressions COMMAND fuzz_replay ${_fuzz_dir}/regressions)
  set_tests_properties(fuzz_regressions PROPERTIES TIMEOUT 600)
endif()

# conformance suite
# morphpack-validate (conformance/validate*.cpp) on the corpus of conformance/<area>/: whole
# reports compared, every rule passing and failing, spec rules = validator codes, altered and
# cut files (conformance/README.md). Uses the Khronos validator through node when installed
# (MORPHPACK_CONFORMANCE_NO_KHRONOS=1 leaves it out).
if(TARGET morphpack_validate)
  morphpack_test(test_conformance test_conformance.cpp)
  target_link_libraries(test_conformance PRIVATE morphpack_validate)
  find_package(nlohmann_json 3 QUIET)
  if(nlohmann_json_FOUND)
    target_link_libraries(test_conformance PRIVATE nlohmann_json::nlohmann_json)
  endif()
endif()

# Installation (cmake --install): find_package, pkg-config, the installed commands.
if(TARGET morphpack AND TARGET morphpack-validate)
  # A sanitizer build installs instrumented libraries: their consumers link the runtime too.
  set(consumer_flags "")
  if(MORPHPACK_SANITIZE)
    set(consumer_flags "-fsanitize=address,undefined")
  endif()
  add_test(NAME Install.PrefixServesFindPackagePkgConfigAndTheValidator
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   "${consumer_flags}")
  set_tests_properties(Install.PrefixServesFindPackagePkgConfigAndTheValidator PROPERTIES TIMEOUT 300)
endif()
