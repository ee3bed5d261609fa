// The one translation unit that compiles tinygltf, against the system nlohmann json
// (nlohmann-json3-dev) and stb (libstb-dev, headers in /usr/include/stb).
//
// Images are never decoded: gltf_model.cpp installs its own image callback that keeps the
// original bytes, so stb_image is compiled only because tinygltf refers to it.
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>
