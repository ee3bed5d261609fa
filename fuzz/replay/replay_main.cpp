// fuzz_replay REGRESSIONS_DIR [TARGET...]: runs every file of REGRESSIONS_DIR/<target>/
// through that target's LLVMFuzzerTestOneInput (linked under another name, without
// libFuzzer), so that ordinary test builds replay every input a fuzzer once crashed on.
// A crash or abort fails the test; so does a regression folder that is missing, and so does
// an input that takes longer than MORPHPACK_FUZZ_REPLAY_SECONDS (default 10, the fuzzers' -timeout) to run: some
// regressions are inputs that once made a target hang.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int FuzzContainerEntry(const uint8_t* data, size_t size);
extern "C" int FuzzSectionsEntry(const uint8_t* data, size_t size);
extern "C" int FuzzObjOffEntry(const uint8_t* data, size_t size);
extern "C" int FuzzRoundtripEntry(const uint8_t* data, size_t size);
extern "C" int FuzzConnectivityEntry(const uint8_t* data, size_t size);

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fuzz_replay REGRESSIONS_DIR [TARGET...]\n");
    return 2;
  }
  struct Target {
    const char* name;
    int (*entry)(const uint8_t*, size_t);
  };
  const Target kTargets[] = {{"fuzz_container", FuzzContainerEntry},
                             {"fuzz_sections", FuzzSectionsEntry},
                             {"fuzz_obj_off", FuzzObjOffEntry},
                             {"fuzz_roundtrip", FuzzRoundtripEntry},
                             {"fuzz_connectivity", FuzzConnectivityEntry}};
  const fs::path root = argv[1];
  double limit = 10.0;
  if (const char* env = std::getenv("MORPHPACK_FUZZ_REPLAY_SECONDS")) limit = std::atof(env);
  int total = 0, slow = 0;
  for (const Target& t : kTargets) {
    if (argc > 2 && std::find_if(argv + 2, argv + argc, [&](const char* a) { return std::strcmp(a, t.name) == 0; }) ==
                        argv + argc) {
      continue;
    }
    const fs::path dir = root / t.name;
    if (!fs::is_directory(dir)) {
      std::fprintf(stderr, "fuzz_replay: missing folder %s\n", dir.string().c_str());
      return 1;
    }
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
      std::ifstream in(p, std::ios::binary);
      std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::printf("%s %s (%zu bytes)\n", t.name, p.filename().string().c_str(), bytes.size());
      std::fflush(stdout);
      // Give the entry point its own heap copy, exactly sized, as libFuzzer does.
      std::vector<uint8_t> copy(bytes);
      static const uint8_t kEmpty = 0;
      const auto start = std::chrono::steady_clock::now();
      t.entry(copy.empty() ? &kEmpty : copy.data(), copy.size());
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (seconds > limit) {
        std::fprintf(stderr, "fuzz_replay: %s %s took %.1f s (limit %.1f s)\n", t.name,
                     p.filename().string().c_str(), seconds, limit);
        ++slow;
      }
      ++total;
    }
  }
  if (slow > 0) {
    std::fprintf(stderr, "fuzz_replay: %d of %d inputs over the time limit\n", slow, total);
    return 1;
  }
  std::printf("fuzz_replay: %d inputs replayed, no crash\n", total);
  return 0;
}
