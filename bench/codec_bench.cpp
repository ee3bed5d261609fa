// codec_bench: the codec on frame sequences, printing bpfv with its breakdown, errors,
// timings and peak memory (the table of docs/codec-results.md). Not a test: it prints figures.
//
//   codec_bench [--kg E]... [--frames A:B] [--levels N] [--fixed K:STEP] [--json] SEQUENCE_DIR...
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "morphpack/metrics.hpp"
#include "morphpack/morphpack.h"

using namespace morphpack;

namespace {

double PeakRssMiB() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// --trace: prints how long each encoder phase took (phases come from the progress callback).
struct Trace {
  double start = 0, last = 0;
  std::string phase;
};
void TraceProgress(double, const char* phase, void* user) {
  Trace* t = static_cast<Trace*>(user);
  if (t->phase != phase) {
    double now = Now();
    if (!t->phase.empty()) std::fprintf(stderr, "  phase %-24s %7.3f s  (peak %.1f MiB at its end)\n", t->phase.c_str(), now - t->last, PeakRssMiB());
    t->phase = phase;
    t->last = now;
  }
}

int Usage() {
  std::fprintf(stderr,
               "usage: codec_bench [--kg E]... [--max-error D] [--frames A:B] [--levels N] [--fixed K:STEP]\n"
               "                   [--offset R] [--rdo L] [--basis-scale G] [--surface] SEQUENCE_DIR...\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> kgs;
  std::vector<std::string> inputs;
  uint32_t begin = 0, end = 0;
  int levels = -1;
  uint32_t fixed_k = 0;
  double fixed_step = 0, max_error = 0;
  bool surface = false;
  double offset = EncoderOptions{}.rounding_offset, basis_scale = 1.0, rdo = EncoderOptions{}.rdo_lambda;
  bool trace = false;
  double queue = EncoderOptions{}.queue_fraction;
  Trace tracer;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--kg" && i + 1 < argc) {
      kgs.push_back(std::atof(argv[++i]));
    } else if (a == "--max-error" && i + 1 < argc) {
      max_error = std::atof(argv[++i]);
    } else if (a == "--frames" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%u:%u", &begin, &end) != 2) return Usage();
    } else if (a == "--levels" && i + 1 < argc) {
      levels = std::atoi(argv[++i]);
    } else if (a == "--fixed" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%u:%lf", &fixed_k, &fixed_step) != 2) return Usage();
    } else if (a == "--offset" && i + 1 < argc) {
      offset = std::atof(argv[++i]);
    } else if (a == "--rdo" && i + 1 < argc) {
      rdo = std::atof(argv[++i]);
    } else if (a == "--basis-scale" && i + 1 < argc) {
      basis_scale = std::atof(argv[++i]);
    } else if (a == "--queue" && i + 1 < argc) {
      queue = std::atof(argv[++i]);
    } else if (a == "--trace") {
      trace = true;
    } else if (a == "--surface") {
      surface = true;
    } else if (!a.empty() && a[0] == '-') {
      return Usage();
    } else {
      inputs.push_back(a);
    }
  }
  if (inputs.empty()) return Usage();
  if (kgs.empty() && max_error == 0 && fixed_k == 0) kgs.push_back(0.1428);
  std::printf("%-16s %6s %5s %4s %3s %3s %8s | %7s %7s %7s %7s %7s %s | %7s %9s %8s %7s %7s %7s %7s %6s %6s\n", "sequence",
              "V", "F", "K", "n", "lv", "step", "bpfv", "basis", "group", "coarse", "levels", "(each level, coarse->fine)",
              "+conn", "KG", "maxerr", "rms", "enc_s", "dec_s", "dec+pos", "MiB", "H/bits");
  for (const std::string& dir : inputs) {
    DynamicMesh mesh;
    double t0 = Now();
    Status st = ReadFrameSequence({dir}, &mesh, begin, end);
    if (!st.ok()) {
      std::fprintf(stderr, "codec_bench: %s\n", st.message.c_str());
      return 1;
    }
    double t_read = Now() - t0;
    const double rss_after_read = PeakRssMiB();
    std::string name = dir;
    while (!name.empty() && name.back() == '/') name.pop_back();
    name = name.substr(name.find_last_of('/') + 1);
    long conn = DracoConnectivityBytes(mesh.triangles, mesh.vertex_count);
    std::vector<EncoderOptions> runs;
    for (double kg : kgs) {
      EncoderOptions o;
      o.target_kg = kg;
      o.max_levels = levels;
      runs.push_back(o);
    }
    if (max_error > 0) {
      EncoderOptions o;
      o.rate_control = EncoderOptions::RateControl::kMaxError;
      o.max_error = max_error;
      o.max_levels = levels;
      runs.push_back(o);
    }
    if (fixed_k) {
      EncoderOptions o;
      o.rate_control = EncoderOptions::RateControl::kFixed;
      o.basis_count = fixed_k;
      o.step = fixed_step;
      o.max_levels = levels;
      runs.push_back(o);
    }
    for (EncoderOptions& o : runs) {
      o.rounding_offset = offset;
      o.rdo_lambda = rdo;
      o.basis_step_scale = basis_scale;
      o.queue_fraction = queue;
      if (trace) {
        tracer = Trace{};
        o.progress = TraceProgress;
        o.progress_user = &tracer;
      }
      EncodeResult res;
      st = Encode(mesh, o, &res);
      const double rss_after_encode = PeakRssMiB();
      if (!st.ok()) {
        std::fprintf(stderr, "codec_bench: %s: %s\n", name.c_str(), st.message.c_str());
        return 1;
      }
      // What a GPU loader calls: sections to basis + coefficients (median of 5 runs).
      std::vector<double> gpu_times;
      for (int rep = 0; rep < 5; ++rep) {
        double tg = Now();
        mpk_decoder* dec = nullptr;
        mpk_decoder_create(res.sections[0].bytes.data(), res.sections[0].bytes.size(), mesh.triangles.data(),
                           mesh.triangles.size(), &dec);
        for (size_t i = 1; i < res.sections.size(); ++i) {
          mpk_decoder_add_section(dec, res.sections[i].bytes.data(), res.sections[i].bytes.size());
        }
        std::vector<float> mean(3 * size_t(mesh.frame_count)), basis(mean.size() * res.stats.basis_count),
            coef(size_t(mesh.vertex_count) * res.stats.basis_count);
        mpk_decoder_get_basis(dec, mean.data(), basis.data());
        mpk_decoder_get_coefficients(dec, coef.data(), res.stats.basis_count);
        mpk_decoder_destroy(dec);
        gpu_times.push_back(Now() - tg);
      }
      std::sort(gpu_times.begin(), gpu_times.end());
      const double t_gpu = gpu_times[2];
      double t1 = Now();
      DynamicMesh decoded;
      st = DecodeSections(res.sections, mesh.triangles, mesh.vertex_count, &decoded);
      double t_dec = Now() - t1;
      if (!st.ok()) {
        std::fprintf(stderr, "codec_bench: %s: decode: %s\n", name.c_str(), st.message.c_str());
        return 1;
      }
      ErrorReport er;
      CompareSequences(mesh, decoded, &er, surface);
      const EncodeStats& s = res.stats;
      const double fv = double(mesh.frame_count) * mesh.vertex_count;
      auto bp = [&](size_t bytes) { return 8.0 * double(bytes) / fv; };
      size_t level_total = 0;
      std::string each;
      for (size_t i = s.level_bytes.size(); i-- > 0;) {
        level_total += s.level_bytes[i];
        char buf[32];
        std::snprintf(buf, sizeof buf, "%s%.3f", each.empty() ? "" : ",", bp(s.level_bytes[i]));
        each += buf;
      }
      size_t total = s.total_bytes();
      std::printf("%-16s %6u %5u %4u %3u %3d %8.4g | %7.4f %7.4f %7.4f %7.4f %7.4f %s | %7.4f %9.5f %8.5f %7.4g %7.2f %7.3f %7.3f %6.1f %6.3f\n",
                  name.c_str(), mesh.vertex_count, mesh.frame_count, s.basis_count, s.level_count, o.max_levels, s.step,
                  bp(total), bp(s.basis_bytes), bp(s.grouping_bytes), bp(s.coarse_bytes), bp(level_total),
                  each.empty() ? "-" : each.c_str(), bp(total + size_t(conn > 0 ? conn : 0)), er.kg_error, er.max_error,
                  er.rms_surface, s.encode_seconds, t_gpu, t_dec, PeakRssMiB(),
                  s.residual_entropy_bits > 0 ? s.residual_coded_bits / s.residual_entropy_bits : 0.0);
      std::string counts;
      for (uint32_t c : s.level_vertex_counts) counts += " " + std::to_string(c);
      std::fprintf(stderr, "  %s: coarse %u vertices; removed per level 1..n:%s\n", name.c_str(), s.coarse_vertex_count,
                   counts.c_str());
      std::fprintf(stderr, "  %s: peak MiB after reading %.1f, after encoding %.1f (input float32 %.1f MiB)\n",
                   name.c_str(), rss_after_read, rss_after_encode,
                   double(mesh.positions.size()) * 4.0 / 1048576.0);
      std::fflush(stdout);
    }
    (void)t_read;
  }
  return 0;
}
