// fuzz_obj_off: morphpack::ReadMeshFile on arbitrary bytes, as an .obj file and as an .off
// file (written to /dev/shm, or the temp folder when /dev/shm is missing). A successful read
// must give finite coordinates and in-range indices.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "morphpack/io.hpp"

namespace {

std::string TempBase() {
  const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  return std::string(dir) + "/morphpack_fuzz_" + std::to_string(getpid());
}

void ReadAs(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  std::vector<float> positions;
  std::vector<uint32_t> triangles;
  morphpack::Status st = morphpack::ReadMeshFile(path, &positions, &triangles);
  std::remove(path.c_str());
  if (!st.ok()) {
    if (st.message.empty()) std::abort();  // every error says what and where
    return;
  }
  if (positions.size() % 3 != 0 || triangles.size() % 3 != 0) std::abort();
  const size_t V = positions.size() / 3;
  for (float p : positions) {
    if (!std::isfinite(p)) std::abort();
  }
  for (uint32_t i : triangles) {
    if (i >= V) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string base = TempBase();
  ReadAs(base + ".obj", data, size);
  ReadAs(base + ".off", data, size);
  return 0;
}
