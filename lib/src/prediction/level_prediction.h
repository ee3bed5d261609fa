// Neighbourhood-average prediction of the vertices a level re-inserts (spec A.8.3), with the
// Laplacian correction, shared by encoder and decoder.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "decimation/decimation_mesh.h"

namespace morphpack {

// Neighbourhood-average prediction from the link (spec A.8.3).
void PredictAverage(const uint32_t* link, uint32_t link_size, const int32_t* q, uint32_t K, int64_t* out);
// Neighbour lists of the mesh at one level (sorted, unique), for the Laplacian correction.
struct Adjacency {
  std::vector<uint32_t> offsets;  // V + 1
  std::vector<uint32_t> neighbours;
};
Adjacency BuildAdjacency(uint32_t vertex_count, const std::vector<Triangle>& triangles);

// The umbrella Laplacians na(N_s(u), k) - q[u][k] of the vertices of M_s (spec A.8.3), each
// computed once, on first use, over contiguous rows. Valid while the rows of M_s's vertices
// do not change, which holds during one LEVEL section (a level writes only the rows of the
// vertices it re-inserts, none of which is in M_s); every link vertex is in several links.
class LevelLaplacians {
 public:
  // expected_rows: an upper bound on the vertices asked for (a level's link entries).
  LevelLaplacians(const Adjacency& coarser, const int32_t* q, uint32_t K, uint32_t vertex_count, size_t expected_rows);
  // The K values of u, or nullptr when N_s(u) is empty (it then adds nothing).
  const int64_t* Row(uint32_t u);
  // K zeros for PredictLevel's Laplacian sums (no allocation per vertex).
  int64_t* ZeroedScratch() {
    scratch_.assign(K_, 0);
    return scratch_.data();
  }

 private:
  const Adjacency& coarser_;
  const int32_t* q_;
  uint32_t K_;
  uint32_t vertex_count_;
  size_t expected_rows_;
  std::vector<uint32_t> slot_;  // per vertex: its row in rows_, kNone or kEmpty; built by Row
  std::vector<int64_t> rows_;
  std::vector<int64_t> scratch_;
  static constexpr uint32_t kNone = 0xFFFFFFFFu, kEmpty = 0xFFFFFFFEu;
};

// Prediction of a vertex re-inserted at a level (spec A.8.3): the neighbourhood average of
// its link, corrected by alpha/4 of the link's own mean Laplacian in the coarser mesh
// (the umbrella average is biased by the curvature of the field; the coarser mesh measures
// it). alpha = 0 is the plain average of the paper, and then `laplacians` is not used.
void PredictLevel(const uint32_t* link, uint32_t link_size, const int32_t* q, uint32_t K, LevelLaplacians* laplacians,
                  int alpha, int64_t* out);
constexpr int kMaxLevelAlpha = 4;

}  // namespace morphpack
