# libFuzzer targets (MORPHPACK_FUZZ=ON, clang). See fuzz/README.md.
#
# The top-level CMakeLists.txt compiles every target with -fsanitize=fuzzer-no-link,address,
# undefined when MORPHPACK_FUZZ is on; here each fuzz target adds libFuzzer's main, and
# fuzz_replay links the same entry points without it to replay fuzz/regressions/ under CTest.

set(MORPHPACK_FUZZ_TARGETS fuzz_container fuzz_sections fuzz_obj_off fuzz_roundtrip fuzz_connectivity)

# What each target links (the sections and round-trip targets need the encoder for their
# seed streams; only the round trip needs the metrics).
set(_fuzz_libs_fuzz_container morphpack_decoder)
set(_fuzz_libs_fuzz_sections morphpack_encoder morphpack_io)
set(_fuzz_libs_fuzz_obj_off morphpack_io)
set(_fuzz_libs_fuzz_roundtrip morphpack_encoder morphpack_metrics)
set(_fuzz_libs_fuzz_connectivity morphpack_encoder)

foreach(t IN LISTS MORPHPACK_FUZZ_TARGETS)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE ${_fuzz_libs_${t}})
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
  target_compile_options(${t} PRIVATE ${MORPHPACK_WARNINGS})
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The glTF reader paths (validator and converter); needs the tools (MORPHPACK_BUILD_TOOLS=ON).
# Seeds: the conformance corpus (conformance/<area>/*.glb|.gltf).
if(TARGET morphpack_gltf AND TARGET morphpack_validate)
  add_executable(fuzz_gltf fuzz_gltf.cpp)
  target_link_libraries(fuzz_gltf PRIVATE morphpack_gltf morphpack_validate)
  target_compile_options(fuzz_gltf PRIVATE ${MORPHPACK_WARNINGS})
  target_link_options(fuzz_gltf PRIVATE -fsanitize=fuzzer,address,undefined)
endif()

# Seed corpora from the project's own generated samples (MakeSampleSequence + Encode +
# PackContainer): make_fuzz_seeds OUTDIR writes OUTDIR/<target>/...
add_executable(make_fuzz_seeds make_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE morphpack_encoder morphpack_io)
target_include_directories(make_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_compile_options(make_fuzz_seeds PRIVATE ${MORPHPACK_WARNINGS})

# Regression replay: every file of fuzz/regressions/<target>/ through that target's
# LLVMFuzzerTestOneInput, no libFuzzer main (the instrumented objects still need the
# sanitizer runtimes, which the global link options provide).
add_executable(fuzz_replay replay/replay_main.cpp replay/replay_container.cpp
               replay/replay_sections.cpp replay/replay_obj_off.cpp replay/replay_roundtrip.cpp
               replay/replay_connectivity.cpp)
target_link_libraries(fuzz_replay PRIVATE morphpack_encoder morphpack_io morphpack_metrics)
target_include_directories(fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_compile_options(fuzz_replay PRIVATE ${MORPHPACK_WARNINGS})
add_test(NAME fuzz_regressions COMMAND fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions)

# Containers made to cost the decoder time (findings F1, F2 in fuzz/README.md).
add_executable(make_fuzz_hostile make_hostile.cpp)
target_link_libraries(make_fuzz_hostile PRIVATE morphpack_encoder)
target_include_directories(make_fuzz_hostile PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_compile_options(make_fuzz_hostile PRIVATE ${MORPHPACK_WARNINGS})
