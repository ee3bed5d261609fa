// decode_sections: how long the decoder spends on each section of a stream (the figures of
// docs/codec-results.md, "Decoder speed"). Not a test: it prints figures.
//
//   decode_sections [--kg E] [--frames A:B] [--levels N] [--reps R] [--static] [--write-mpk FILE] SEQUENCE_DIR...
//
// Each sequence is encoded as `morphpack pack --required` encodes it (target KG E, default
// 0.1428; CONNECTIVITY section in the stream), then decoded R times (default 15) through the
// C API: mpk_decoder_create on the HEADER, one mpk_decoder_add_section per section, nothing
// else (no query, so the lazy prediction of unrefined levels, spec A.8.5, is not included).
// Prints the median time of each section and of their sum. --write-mpk also writes the
// stream as a standalone container (spec A.10; of the last sequence given).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "morphpack/morphpack.h"

using namespace morphpack;

namespace {

int Usage() {
  std::fprintf(stderr,
               "usage: decode_sections [--kg E] [--frames A:B] [--levels N] [--reps R] [--static] [--write-mpk FILE] "
               "SEQUENCE_DIR...\n");
  return 2;
}

const char* SectionName(SectionKind kind) {
  switch (kind) {
    case SectionKind::kHeader: return "HEADER";
    case SectionKind::kBasis: return "BASIS";
    case SectionKind::kGrouping: return "GROUPING";
    case SectionKind::kCoarse: return "COARSE";
    case SectionKind::kLevel: return "LEVEL";
    case SectionKind::kConnectivity: return "CONNECTIVITY";
  }
  return "?";
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  double kg = 0.1428;
  uint32_t begin = 0, end = 0, reps = 15;
  int levels = -1;
  std::vector<std::string> dirs;
  std::string mpk_path;
  bool static_tables = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--kg" && i + 1 < argc) {
      kg = std::atof(argv[++i]);
    } else if (a == "--frames" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%u:%u", &begin, &end) != 2) return Usage();
    } else if (a == "--levels" && i + 1 < argc) {
      levels = std::atoi(argv[++i]);
    } else if (a == "--reps" && i + 1 < argc) {
      reps = uint32_t(std::max(1, std::atoi(argv[++i])));
    } else if (a == "--static") {
      static_tables = true;
    } else if (a == "--write-mpk" && i + 1 < argc) {
      mpk_path = argv[++i];
    } else if (!a.empty() && a[0] == '-') {
      return Usage();
    } else {
      dirs.push_back(a);
    }
  }
  if (dirs.empty()) return Usage();
  for (const std::string& dir : dirs) {
    DynamicMesh mesh;
    Status st = ReadFrameSequence({dir}, &mesh, begin, end);
    if (!st.ok()) {
      std::fprintf(stderr, "decode_sections: %s: %s\n", dir.c_str(), st.message.c_str());
      return 1;
    }
    EncoderOptions o;
    o.target_kg = kg;
    o.max_levels = levels;
    o.connectivity_in_stream = true;
    o.static_tables = static_tables;
    EncodeResult enc;
    st = Encode(mesh, o, &enc);
    if (!st.ok()) {
      std::fprintf(stderr, "decode_sections: %s: %s\n", dir.c_str(), st.message.c_str());
      return 1;
    }
    if (!mpk_path.empty()) {
      const std::vector<uint8_t> bytes = PackContainer(mesh, enc);
      std::FILE* out = std::fopen(mpk_path.c_str(), "wb");
      const bool written = out != nullptr && std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
      if (out != nullptr && std::fclose(out) != 0) {
        std::fprintf(stderr, "decode_sections: %s: cannot write\n", mpk_path.c_str());
        return 1;
      }
      if (!written) {
        std::fprintf(stderr, "decode_sections: %s: cannot write\n", mpk_path.c_str());
        return 1;
      }
    }
    const auto& secs = enc.sections;
    std::vector<std::vector<double>> ms(secs.size());
    std::vector<double> total;
    for (uint32_t r = 0; r < reps; ++r) {
      using clk = std::chrono::steady_clock;
      double sum = 0;
      auto t0 = clk::now();
      mpk_decoder* d = nullptr;
      if (mpk_decoder_create(secs[0].bytes.data(), secs[0].bytes.size(), nullptr, 0, &d) != MPK_OK) {
        std::fprintf(stderr, "decode_sections: %s: the HEADER does not decode\n", dir.c_str());
        return 1;
      }
      auto t1 = clk::now();
      ms[0].push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      sum += ms[0].back();
      for (size_t i = 1; i < secs.size(); ++i) {
        auto a = clk::now();
        mpk_result res = mpk_decoder_add_section(d, secs[i].bytes.data(), secs[i].bytes.size());
        auto b = clk::now();
        if (res != MPK_OK) {
          std::fprintf(stderr, "decode_sections: %s: section %zu: %s\n", dir.c_str(), i, mpk_decoder_last_message(d));
          mpk_decoder_destroy(d);
          return 1;
        }
        ms[i].push_back(std::chrono::duration<double, std::milli>(b - a).count());
        sum += ms[i].back();
      }
      mpk_decoder_destroy(d);
      total.push_back(sum);
    }
    std::printf("%s: V %u, F %u, K %u, %u levels, %zu sections, median of %u decodes\n", dir.c_str(),
                mesh.vertex_count, mesh.frame_count, enc.stats.basis_count, enc.stats.level_count, secs.size(),
                reps);
    for (size_t i = 0; i < secs.size(); ++i) {
      std::printf("  %-12s", SectionName(secs[i].kind));
      if (secs[i].kind == SectionKind::kLevel) {
        std::printf(" %2u", secs[i].level);
      } else {
        std::printf("   ");
      }
      std::printf(" %8zu bytes %9.3f ms\n", secs[i].bytes.size(), Median(ms[i]));
    }
    std::printf("  total                            %9.3f ms\n", Median(total));
  }
  return 0;
}
