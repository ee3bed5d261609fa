// fuzz_gltf: the glTF reader paths on arbitrary bytes: the validator
// (morphpack-validate's ValidateBytes, which also decodes every stream), and the converter's
// load + extension parsing + decode + rule checks + unpack, as `morphpack unpack` and `info`
// run them. Nothing may crash, hang, or read out of bounds; errors are expected.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "extension.hpp"
#include "gltf_model.hpp"
#include "gltf_unpack.hpp"
#include "validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<uint8_t> bytes(data, data + size);
  // 1. The validator, in memory, without the Khronos part (no child processes in a fuzzer).
  mpvalidate::Options options;
  options.khronos = false;
  mpvalidate::Report report = mpvalidate::ValidateBytes(bytes, "fuzz.glb", "", options);
  (void)report.Count(0);

  // 2. The converter's reading path, from a file as the command line reads it.
  static const std::string path = "/dev/shm/fuzz_gltf_" + std::to_string(getpid()) + ".glb";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  mpgltf::Document doc;
  if (mpgltf::LoadDocument(path, &doc).ok()) {
    std::vector<std::pair<int, mpgltf::MeshExtension>> exts;
    if (mpgltf::ParseAllExtensions(doc, &exts).ok()) {
      std::vector<mpgltf::DecodedMesh> decoded;
      bool all = true;
      for (const auto& e : exts) {
        mpgltf::DecodedMesh d;
        if (!mpgltf::DecodeMeshExtension(doc, e.first, e.second, -1, true, &d).ok()) {
          all = false;
          break;
        }
        decoded.push_back(std::move(d));
      }
      if (all) (void)mpgltf::CheckDocumentRules(doc, exts, decoded);
    }
    std::vector<std::string> notes;
    (void)mpgltf::UnpackDocument(&doc, -1, &notes);
  }
  std::remove(path.c_str());
  return 0;
}
