// Encoder stage 6: rate control. The search over basis size K, step and level count for the
// smallest stream that meets the target (EncoderOptions::RateControl), then the check of the
// target on the decoded positions.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bitstream/format.h"
#include "bitstream/section_encoder.h"
#include "coding/basis_encoder.h"
#include "encoder/stages.h"

namespace morphpack {
namespace internal {

// Codes a trial for level counts in [n_lo, n_hi] and keeps the smallest stream. The size is
// close to unimodal in the level count, so a local search from `start` suffices: it walks in
// the direction that shrinks the stream and stops at the first count that does not.
Coded CodeTrial(const Analysis& an, const Trial& t, uint32_t n_lo, uint32_t n_hi, double offset, bool want_max,
                uint32_t start) {
  size_t basis = FrameSection(kSectionBasis, 0, EncodeBasisPayload(t.basis, an.static_tables)).size() +
                 size_t(an.container_bytes_per_basis * double(t.K));
  std::vector<size_t> sizes(n_hi + 1, 0);
  // Only the best count's coefficients are kept (each candidate's are V x K integers).
  std::vector<int32_t> best_q, q;
  size_t best_size = std::numeric_limits<size_t>::max();
  auto size_of = [&](uint32_t n) {
    if (sizes[n] == 0) {
      sizes[n] = HeaderSectionSize(n) + basis + an.grouping_sections[n].size() +
                 EncodeCoefficients(an, t, n, offset, false, &q).total();
      if (sizes[n] < best_size) {
        best_size = sizes[n];
        best_q.swap(q);
      }
    }
    return sizes[n];
  };
  uint32_t best = std::min(std::max(start, n_lo), n_hi);
  size_of(best);
  for (int dir : {+1, -1}) {
    uint32_t n = best;
    while ((dir > 0 && n < n_hi) || (dir < 0 && n > n_lo)) {
      n = uint32_t(int(n) + dir);
      if (size_of(n) < sizes[best]) {
        best = n;
      } else {
        break;
      }
    }
  }
  Coded c;
  c.levels = best;
  c.bytes = sizes[best];
  c.q = std::move(best_q);
  c.error_energy = t.base_error + QuantizationError(t, c.q);
  if (want_max) c.max_error = MaxError(an, t, c.q);
  return c;
}

Status RateControl(const DynamicMesh& mesh, const EncoderOptions& options, const Analysis& an, Trial* best_out,
                   uint32_t* levels, CoefficientSections* cs_out, std::vector<int32_t>* q_out,
                   MeasuredError* measured_out) {
  const uint32_t V = an.V;
  const uint32_t kmax = uint32_t(an.pca.basis.cols());
  const uint32_t N = an.decimation.steps;
  // -1: the encoder picks the level count; N: exactly min(N, what decimation produced).
  const uint32_t n_lo = options.max_levels < 0 ? 0 : N;
  const double offset = options.rounding_offset;
  Progress(options, 0.35, "rate-distortion search");
  Trial best;
  Coded best_coded;
  best_coded.bytes = std::numeric_limits<size_t>::max();
  if (options.rate_control == EncoderOptions::RateControl::kFixed) {
    double step = options.step > 0 ? options.step : an.bbox_diagonal / 4096.0;
    if (!RunTrial(an, options.basis_count, step, options.basis_step_scale, &best)) {
      return Status::Error(StatusCode::kInvalidArgument, "step too small for the coefficient range");
    }
    best_coded = CodeTrial(an, best, n_lo, N, offset, true, N);
  } else {
    const bool by_max = options.rate_control == EncoderOptions::RateControl::kMaxError;
    const double target = by_max ? options.max_error * an.bbox_diagonal
                                 : (options.target_kg / 100.0) * (options.target_kg / 100.0) * an.kg_denominator;
    auto metric = [&](const Coded& c) { return by_max ? c.max_error : c.error_energy; };
    // Truncation error of K vectors: the energy PCA leaves out.
    std::vector<double> tail(kmax + 1, 0.0);
    double captured = 0;
    for (uint32_t k = 0; k <= kmax; ++k) {
      tail[k] = std::max(0.0, an.kg_denominator - captured);
      if (k < kmax) captured += an.pca.energy(k);
    }
    // For a given K, the largest step whose coded result meets the target (the error grows
    // with the step): a secant search on the error model tail + a step^2, kept bracketed.
    // The step search codes with one level count (the best so far): the error hardly
    // depends on it. The level count is then chosen for the step found, and the step
    // shrunk if that choice moved the error over the target.
    uint32_t n_guess = n_lo == N ? N : 0;
    auto solve_step = [&](uint32_t K, Trial* out_trial, Coded* out_coded) -> bool {
      double budget = by_max ? target : target - tail[K];
      if (!(budget > 0)) return false;
      double step = by_max ? target * 0.5 : std::sqrt(12.0 * budget / (1.5 * double(V) * double(K)));
      if (best.valid && !by_max) {
        // Warm start from the best K so far: the step scales with the error budget per coefficient.
        double prev_budget = target - tail[best.K];
        if (prev_budget > 0) step = best.step * std::sqrt((budget / double(K)) / (prev_budget / double(best.K)));
      } else if (best.valid) {
        step = best.step;
      }
      double lo = 0, hi = 0;  // lo: a step that meets the target; hi: one that does not
      bool have = false;
      for (int it = 0; it < 14; ++it) {
        Trial t;
        if (!RunTrial(an, K, step, options.basis_step_scale, &t)) {
          lo = step;  // coefficients overflow the quantizer range: go up
          step *= 2;
          continue;
        }
        Coded c = CodeTrial(an, t, n_guess, n_guess, offset, by_max, n_guess);
        double e = metric(c);
        if (e <= target) {
          lo = step;
          if (!have || step > out_trial->step) {
            *out_trial = std::move(t);
            *out_coded = std::move(c);
          }
          have = true;
          if (e >= 0.98 * target) break;
        } else {
          hi = step;
        }
        double base = by_max ? 0.0 : std::min(tail[K], 0.9 * e);
        double ratio = (target - base) / std::max(e - base, 1e-300);
        double next = step * std::sqrt(std::max(ratio, 1e-6)) * 0.997;
        if (by_max) next = step * std::max(std::min(target / std::max(e, 1e-300), 4.0), 0.25) * 0.99;
        if (hi > 0 && next >= hi) next = lo > 0 ? std::sqrt(lo * hi) : hi * 0.7;
        if (lo > 0 && next <= lo) next = hi > 0 ? std::sqrt(lo * hi) : lo * 1.3;
        step = next;
      }
      if (!have) return false;
      if (n_lo == N) return true;
      // Level count for this step; keep it only while the target still holds.
      for (int shrink = 0; shrink < 8; ++shrink) {
        Coded c = CodeTrial(an, *out_trial, n_lo, N, offset, by_max, n_guess);
        if (metric(c) <= target) {
          if (c.bytes < out_coded->bytes || out_coded->levels != c.levels) *out_coded = std::move(c);
          return true;
        }
        Trial t;
        if (!RunTrial(an, K, out_trial->step * 0.995, options.basis_step_scale, &t)) break;
        *out_trial = std::move(t);
      }
      *out_coded = CodeTrial(an, *out_trial, n_guess, n_guess, offset, by_max, n_guess);
      return metric(*out_coded) <= target;
    };
    uint32_t k_start = 1;
    if (!by_max) {
      while (k_start < kmax && tail[k_start] > 0.85 * target) ++k_start;
    } else {
      k_start = std::min<uint32_t>(kmax, 4);
    }
    // Walk K upward from the smallest feasible size; stop after two sizes worse than the
    // best. The level count is optimised for each K.
    uint32_t worse = 0;
    uint32_t K = k_start;
    uint32_t stride = std::max<uint32_t>(1, k_start / 8);
    while (K <= kmax) {
      Trial t;
      Coded c;
      if (solve_step(K, &t, &c)) {
        if (c.bytes < best_coded.bytes) {
          best = std::move(t);
          best_coded = std::move(c);
          n_guess = best_coded.levels;
          worse = 0;
        } else if (++worse >= 2) {
          break;
        }
      }
      Progress(options, 0.35 + 0.6 * double(K - k_start + 1) / double(kmax - k_start + 1), "rate-distortion search");
      K += stride;
    }
    // A cap on K from the caller (max_basis: an engine's morph-target limit) may fall between
    // two strides; a walk that was still improving when it reached the cap tries the cap too.
    if (options.max_basis != 0 && kmax == options.max_basis && worse < 2 && K - stride < kmax) {
      Trial t;
      Coded c;
      if (solve_step(kmax, &t, &c) && c.bytes < best_coded.bytes) {
        best = std::move(t);
        best_coded = std::move(c);
      }
    }
    if (!best.valid) {
      return Status::Error(StatusCode::kUnsupported, "no basis size and step meet the requested error");
    }
  }
  Progress(options, 0.95, "writing");
  const uint32_t n = best_coded.levels;
  std::vector<int32_t> q;
  CoefficientSections cs = EncodeCoefficients(an, best, n, offset, true, &q);
  MeasuredError measured = MeasureDecoded(mesh, best, q, options.vertex_weights);
  if (options.rate_control != EncoderOptions::RateControl::kFixed) {
    // The target holds for the decoded positions, not only for the analytic estimate the
    // search used (A.12.8): while the measured error is above it, the step shrinks by the
    // ratio of the two (the error is nearly proportional to the step at this point), at
    // least by 0.05 %, doubling each round. The 1e-9 margin covers the order of summation
    // (the caller may measure over another vertex numbering).
    const bool by_max = options.rate_control == EncoderOptions::RateControl::kMaxError;
    const double goal = (by_max ? options.max_error : options.target_kg) * (1.0 - 1e-9);
    double least = 0.0005;
    for (int round = 0;; ++round) {
      const double e = by_max ? measured.max_error : measured.kg;
      if (e <= goal) break;
      if (round == 10) {
        return Status::Error(StatusCode::kUnsupported,
                             std::string("the decoded positions miss the requested ") + (by_max ? "maximum error" : "KG error") +
                                 " (" + std::to_string(e) + ") even with a step " + std::to_string(best.step));
      }
      const double factor = std::min(1.0 - least, goal / e);
      least *= 2;
      Trial t;
      if (!RunTrial(an, best.K, best.step * factor, options.basis_step_scale, &t)) {
        return Status::Error(StatusCode::kUnsupported, "step too small for the coefficient range after the error check");
      }
      best = std::move(t);
      cs = EncodeCoefficients(an, best, n, offset, true, &q);
      measured = MeasureDecoded(mesh, best, q, options.vertex_weights);
    }
  }
  *best_out = std::move(best);
  *levels = n;
  *cs_out = std::move(cs);
  *q_out = std::move(q);
  *measured_out = measured;
  return Status::Ok();
}

}  // namespace internal
}  // namespace morphpack
