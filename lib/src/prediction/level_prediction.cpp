#include "prediction/level_prediction.h"

#include <algorithm>

#include "prediction/rounding.h"

namespace morphpack {

void PredictAverage(const uint32_t* link, uint32_t link_size, const int32_t* q, uint32_t K, int64_t* out) {
  for (uint32_t k = 0; k < K; ++k) out[k] = 0;
  for (uint32_t i = 0; i < link_size; ++i) {
    const int32_t* row = q + size_t(link[i]) * K;
    for (uint32_t k = 0; k < K; ++k) out[k] += row[k];
  }
  for (uint32_t k = 0; k < K; ++k) out[k] = NeighbourhoodAverage(out[k], link_size);
}

Adjacency BuildAdjacency(uint32_t vertex_count, const std::vector<Triangle>& triangles) {
  // Both directions of every edge, bucketed by their first vertex (a counting sort into one
  // flat array), then each bucket sorted and deduplicated in place: no list per vertex.
  Adjacency adj;
  std::vector<uint32_t> start(size_t(vertex_count) + 1, 0);
  for (const Triangle& t : triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
      if (a == b) continue;
      start[a + 1]++;
      start[b + 1]++;
    }
  }
  for (uint32_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> all(start[vertex_count]);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const Triangle& t : triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
      if (a == b) continue;
      all[fill[a]++] = b;
      all[fill[b]++] = a;
    }
  }
  adj.offsets.resize(size_t(vertex_count) + 1);
  adj.offsets[0] = 0;
  uint32_t out = 0;
  for (uint32_t v = 0; v < vertex_count; ++v) {
    auto first = all.begin() + std::ptrdiff_t(start[v]), last = all.begin() + std::ptrdiff_t(start[v + 1]);
    std::sort(first, last);
    last = std::unique(first, last);
    for (auto it = first; it != last; ++it) all[out++] = *it;  // out <= start[v]: never ahead
    adj.offsets[v + 1] = out;
  }
  all.resize(out);
  adj.neighbours = std::move(all);
  return adj;
}

LevelLaplacians::LevelLaplacians(const Adjacency& coarser, const int32_t* q, uint32_t K, uint32_t vertex_count,
                                 size_t expected_rows)
    : coarser_(coarser), q_(q), K_(K), vertex_count_(vertex_count), expected_rows_(expected_rows) {}

const int64_t* LevelLaplacians::Row(uint32_t u) {
  if (slot_.empty()) {
    // Allocated on the first request: a level decoded with alpha = 0 never asks.
    slot_.assign(vertex_count_, kNone);
    rows_.reserve(std::min<size_t>(expected_rows_, vertex_count_) * K_);
  }
  uint32_t slot = slot_[u];
  if (slot == kEmpty) return nullptr;
  if (slot == kNone) {
    const uint32_t b = coarser_.offsets[u], e = coarser_.offsets[u + 1];
    if (e == b) {
      slot_[u] = kEmpty;
      return nullptr;
    }
    slot = slot_[u] = uint32_t(rows_.size() / K_);
    rows_.resize(rows_.size() + K_, 0);
    int64_t* row = rows_.data() + size_t(slot) * K_;
    for (uint32_t j = b; j < e; ++j) {
      const int32_t* w = q_ + size_t(coarser_.neighbours[j]) * K_;
      for (uint32_t k = 0; k < K_; ++k) row[k] += w[k];
    }
    const int32_t* qu = q_ + size_t(u) * K_;
    for (uint32_t k = 0; k < K_; ++k) row[k] = NeighbourhoodAverage(row[k], e - b) - int64_t(qu[k]);
  }
  return rows_.data() + size_t(slot) * K_;
}

void PredictLevel(const uint32_t* link, uint32_t link_size, const int32_t* q, uint32_t K, LevelLaplacians* laplacians,
                  int alpha, int64_t* out) {
  // K = 0 (spec A.1.1) predicts nothing; LevelLaplacians::Row divides by K.
  if (alpha == 0 || K == 0) {
    PredictAverage(link, link_size, q, K, out);
    return;
  }
  // a = sum of the link's values, c = sum of their Laplacians; integer sums, so the order
  // of the spec's per-k loop does not matter. out holds a first, then the prediction.
  const int64_t n = link_size;
  int64_t* c = laplacians->ZeroedScratch();
  for (uint32_t k = 0; k < K; ++k) out[k] = 0;
  for (uint32_t i = 0; i < link_size; ++i) {
    const int32_t* row = q + size_t(link[i]) * K;
    for (uint32_t k = 0; k < K; ++k) out[k] += row[k];
    const int64_t* lap = laplacians->Row(link[i]);
    if (lap == nullptr) continue;
    for (uint32_t k = 0; k < K; ++k) c[k] += lap[k];
  }
  // round((4a - alpha c) / (4n)), half up: floor((8a - 2 alpha c + 4n) / (8n)).
  for (uint32_t k = 0; k < K; ++k) out[k] = FloorDivFast(8 * out[k] - 2 * int64_t(alpha) * c[k] + 4 * n, 8 * n);
}

}  // namespace morphpack
