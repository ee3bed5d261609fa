# The morphpack command line: glTF in and out. Uses only the library's public API.
#
# The files follow the pipeline:
#   gltf_model    load / save a glTF (tinygltf), checked accessor access, buffer compaction
#   gltf_read     find meshes with morph animation, sample their clips into frames
#   weld          glTF vertices -> codec vertices (equal trajectories), welded triangles
#   gltf_write    pack: the EXT_morph_pca_compression mesh extension (spec/README.md)
#   gltf_unpack   decode the extension into standard glTF (also the pack fallback)
#   sample        the generated sample sequence as a vertex-cache glTF
#   cli           argument parsing and the commands (main.cpp only calls RunCli)

find_package(nlohmann_json 3 QUIET)
find_path(MORPHPACK_STB_INCLUDE_DIR stb_image.h PATHS /usr/include/stb NO_DEFAULT_PATH)
find_path(MORPHPACK_TINYGLTF_INCLUDE_DIR tiny_gltf.h)
if(NOT MORPHPACK_TINYGLTF_INCLUDE_DIR OR NOT MORPHPACK_STB_INCLUDE_DIR)
  message(WARNING "gltf-tools: tiny_gltf.h or stb_image.h not found; the morphpack tool is not built")
  return()
endif()

# tinygltf is compiled once, in tinygltf_impl.cpp, against the system nlohmann json and stb.
add_library(morphpack_gltf STATIC
  tinygltf_impl.cpp
  gltf_model.cpp
  gltf_refs.cpp
  gltf_read.cpp
  weld.cpp
  extension.cpp
  batch.cpp
  gltf_write.cpp
  gltf_unpack.cpp
  sample.cpp
  cli.cpp
)
target_include_directories(morphpack_gltf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${MORPHPACK_TINYGLTF_INCLUDE_DIR} ${MORPHPACK_STB_INCLUDE_DIR})
target_link_libraries(morphpack_gltf PUBLIC morphpack_encoder morphpack_decoder morphpack_io
  morphpack_metrics)
# `info` checks the rules of spec section 6 through the validator's library (conformance/), the
# one place they are written.
target_link_libraries(morphpack_gltf PRIVATE morphpack_validate)
if(nlohmann_json_FOUND)
  target_link_libraries(morphpack_gltf PRIVATE nlohmann_json::nlohmann_json)
endif()
target_compile_options(morphpack_gltf PRIVATE ${MORPHPACK_WARNINGS})
set_source_files_properties(tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")

add_executable(morphpack main.cpp)
target_link_libraries(morphpack PRIVATE morphpack_gltf)
target_compile_options(morphpack PRIVATE ${MORPHPACK_WARNINGS})
install(TARGETS morphpack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
