// Triangle-list coder (spec/connectivity.md). The encoder and the decoder run the very same
// gate machine (GateMachine below) and the very same context selection, so the only thing the
// encoder adds is the choice of which remaining triangle to report across a gate.
#include "common/connectivity_coder.h"

#include <algorithm>

#include "common/range_coder.h"

namespace morphpack {

namespace {

constexpr uint32_t kNil = 0xFFFFFFFFu;

// Previous-symbol classes (spec 4.3): the context of every symbol is the class of the
// triangle coded just before it.
enum PrevClass : int {
  kPrevSeed = 0,
  kPrevNew,
  kPrevRight,
  kPrevLeft,
  kPrevClose,
  kPrevDeep,
  kPrevExplicit,
  kPrevCount
};

// Candidate shapes at a gate (spec 4.2), from the first right and left candidates.
enum Shape : int { kShapeNone = 0, kShapeRight, kShapeLeft, kShapeBoth, kShapeSame, kShapeCount };

// Candidate slots in coding order (spec 4.2): the newest and second-newest open gates leaving
// b (right) and entering a (left).
enum Slot : int { kSlotRight = 0, kSlotLeft, kSlotRight2, kSlotLeft2, kSlotCount };

// An open half-edge from -> to of a decoded triangle, waiting for the triangle across it
// (which contains to -> from). Each gate is linked into the list of gates leaving `from` and
// the list of gates entering `to`, newest first, so the candidates of spec 4.2 are found in
// constant time whatever the stream says (the decoder must stay linear).
struct Gate {
  uint32_t from, to;
  uint32_t out_prev, out_next;  // list of gates leaving `from`
  uint32_t in_prev, in_next;    // list of gates entering `to`
  bool open;
};

struct Candidates {
  uint32_t gate[kSlotCount] = {kNil, kNil, kNil, kNil};    // the slot's gate, if any
  uint32_t vertex[kSlotCount] = {kNil, kNil, kNil, kNil};  // its far vertex
  bool valid[kSlotCount] = {false, false, false, false};   // usable as a symbol (spec 4.2)
  int shape = kShapeNone;
};

// The gate machine of spec section 4. Vertex ids are whatever the caller uses (the encoder its
// old ids, the decoder the new ones): the machine's behaviour depends only on equality of ids.
class GateMachine {
 public:
  // The per-vertex lists cover vertices 0..Reach()-1. The encoder reaches all vertices at
  // once; the decoder (which meets its vertices in index order) extends them one vertex at a
  // time, so that its memory follows what the payload decodes, not the counts it is given.
  explicit GateMachine(uint32_t vertex_count)
      : out_head_(vertex_count, kNil), in_head_(vertex_count, kNil) {}

  uint32_t Reach() const { return uint32_t(out_head_.size()); }
  void ReachOneMore() {
    out_head_.push_back(kNil);
    in_head_.push_back(kNil);
  }

  // Pops gates until an open one; false when the stack is empty (spec 4.1: then a seed).
  bool PopOpen(uint32_t* g) {
    while (!stack_.empty()) {
      uint32_t top = stack_.back();
      stack_.pop_back();
      if (gates_[top].open) {
        *g = top;
        return true;
      }
    }
    return false;
  }

  const Gate& gate(uint32_t g) const { return gates_[g]; }

  void Close(uint32_t g) {
    Gate& x = gates_[g];
    if (!x.open) return;
    x.open = false;
    if (x.out_prev != kNil) gates_[x.out_prev].out_next = x.out_next; else out_head_[x.from] = x.out_next;
    if (x.out_next != kNil) gates_[x.out_next].out_prev = x.out_prev;
    if (x.in_prev != kNil) gates_[x.in_prev].in_next = x.in_next; else in_head_[x.to] = x.in_next;
    if (x.in_next != kNil) gates_[x.in_next].in_prev = x.in_prev;
  }

  void Add(uint32_t from, uint32_t to) {
    uint32_t id = uint32_t(gates_.size());
    Gate x{from, to, kNil, out_head_[from], kNil, in_head_[to], true};
    if (x.out_next != kNil) gates_[x.out_next].out_prev = id;
    if (x.in_next != kNil) gates_[x.in_next].in_prev = id;
    out_head_[from] = id;
    in_head_[to] = id;
    gates_.push_back(x);
    stack_.push_back(id);
  }

  // Spec 4.2: candidates for the third vertex across gate a -> b (the gate itself is closed).
  Candidates Find(uint32_t a, uint32_t b) const {
    Candidates c;
    uint32_t r = out_head_[b], l = in_head_[a];
    c.gate[kSlotRight] = r;
    c.gate[kSlotLeft] = l;
    c.gate[kSlotRight2] = r != kNil ? gates_[r].out_next : kNil;
    c.gate[kSlotLeft2] = l != kNil ? gates_[l].in_next : kNil;
    for (int s = 0; s < kSlotCount; ++s) {
      uint32_t g = c.gate[s];
      if (g == kNil) continue;
      uint32_t v = (s == kSlotRight || s == kSlotRight2) ? gates_[g].to : gates_[g].from;
      c.vertex[s] = v;
      bool ok = v != a && v != b;
      for (int e = 0; e < s && ok; ++e) ok = !(c.valid[e] && c.vertex[e] == v);
      c.valid[s] = ok;
    }
    bool right = c.valid[kSlotRight];
    if (right && c.gate[kSlotLeft] != kNil && c.vertex[kSlotLeft] == c.vertex[kSlotRight]) {
      c.shape = kShapeSame;
    } else if (right && c.valid[kSlotLeft]) {
      c.shape = kShapeBoth;
    } else if (right) {
      c.shape = kShapeRight;
    } else if (c.valid[kSlotLeft]) {
      c.shape = kShapeLeft;
    }
    return c;
  }

  // Spec 4.4: triangle (b, a, c) attached across gate a -> b. Edge c -> b closes the first right
  // slot gate b -> c and edge a -> c the first left slot gate c -> a (they are its twins);
  // otherwise each becomes a new gate, c -> b pushed first so that a -> c is examined next.
  void Attach(const Candidates& cand, uint32_t a, uint32_t b, uint32_t c) {
    uint32_t right = kNil, left = kNil;
    for (int s : {kSlotRight, kSlotRight2}) {
      if (cand.gate[s] != kNil && cand.vertex[s] == c) {
        right = cand.gate[s];
        break;
      }
    }
    for (int s : {kSlotLeft, kSlotLeft2}) {
      if (cand.gate[s] != kNil && cand.vertex[s] == c) {
        left = cand.gate[s];
        break;
      }
    }
    if (right != kNil) Close(right);
    if (left != kNil) Close(left);
    if (right == kNil) Add(c, b);
    if (left == kNil) Add(a, c);
  }

  // Spec 4.1: a non-degenerate seed (v0, v1, v2) opens its three edges; v0 -> v1 on top.
  void AddSeed(uint32_t v0, uint32_t v1, uint32_t v2) {
    Add(v2, v0);
    Add(v1, v2);
    Add(v0, v1);
  }

 private:
  std::vector<uint32_t> out_head_, in_head_;
  std::vector<Gate> gates_;
  std::vector<uint32_t> stack_;
};

// All adaptive models of the stream (spec section 3), in one place so encoder and decoder
// select them identically.
struct Models {
  BitModel exists[2][2][kShapeCount];  // [repeat query][previous first query found one][shape]
  BitModel slot[2][kPrevCount][kShapeCount];  // first right, first left
  BitModel fresh[kPrevCount][kShapeCount];
  BitModel deep[2];                           // second right, second left
  BitModel seed_fresh[3];
  IntegerContext explicit_vertex;
  IntegerContext seed_vertex;
};

// The model of each slot's bit (spec 4.3).
BitModel* SlotModel(Models* m, int s, int prev, int shape) {
  return s < kSlotRight2 ? &m->slot[s][prev][shape] : &m->deep[s - kSlotRight2];
}

bool IsDegenerate(uint32_t x, uint32_t y, uint32_t z) { return x == y || y == z || z == x; }

}  // namespace

Status EncodeConnectivity(uint32_t vertex_count, const std::vector<uint32_t>& triangles,
                          ConnectivityEncoding* out) {
  if (triangles.size() % 3 != 0) {
    return Status::Error(StatusCode::kInvalidArgument, "connectivity: index count is not a multiple of 3");
  }
  if (vertex_count > kConnectivityMaxVertices) {
    return Status::Error(StatusCode::kInvalidArgument, "connectivity: more than 2^24 vertices");
  }
  if (triangles.size() / 3 > kConnectivityMaxTriangles) {
    return Status::Error(StatusCode::kInvalidArgument, "connectivity: more than 2^25 triangles");
  }
  for (size_t i = 0; i < triangles.size(); ++i) {
    if (triangles[i] >= vertex_count) {
      return Status::Error(StatusCode::kInvalidArgument,
                           "connectivity: index " + std::to_string(triangles[i]) + " of triangle " +
                               std::to_string(i / 3) + " is not below the vertex count " +
                               std::to_string(vertex_count));
    }
  }
  const uint32_t V = vertex_count;
  const uint32_t T = uint32_t(triangles.size() / 3);

  // Half-edges of the non-degenerate triangles grouped by origin, sorted by destination, so
  // "the remaining triangles containing b -> a" is a binary search (degenerate triangles are
  // only ever coded as seeds, spec 4.6).
  struct HalfEdge {
    uint32_t to, third, tri;
  };
  std::vector<uint32_t> first(size_t(V) + 1, 0);
  for (uint32_t t = 0; t < T; ++t) {
    const uint32_t* v = &triangles[size_t(t) * 3];
    if (IsDegenerate(v[0], v[1], v[2])) continue;
    for (int k = 0; k < 3; ++k) first[v[k] + 1]++;
  }
  for (uint32_t v = 0; v < V; ++v) first[v + 1] += first[v];
  std::vector<HalfEdge> half(first[V]);
  {
    std::vector<uint32_t> fill(first.begin(), first.end() - 1);
    for (uint32_t t = 0; t < T; ++t) {
      const uint32_t* v = &triangles[size_t(t) * 3];
      if (IsDegenerate(v[0], v[1], v[2])) continue;
      for (int k = 0; k < 3; ++k) half[fill[v[k]]++] = {v[(k + 1) % 3], v[(k + 2) % 3], t};
    }
  }
  for (uint32_t v = 0; v < V; ++v) {
    std::sort(half.begin() + first[v], half.begin() + first[v + 1], [](const HalfEdge& x, const HalfEdge& y) {
      return x.to != y.to ? x.to < y.to : x.tri < y.tri;
    });
  }

  out->bytes.clear();
  out->triangles.clear();
  out->triangles.reserve(triangles.size());
  out->new_from_old.assign(V, kNil);
  std::vector<uint8_t> visited(T, 0);
  uint32_t next_index = 0;
  uint32_t count = 0;
  uint32_t seed_cursor = 0;
  int prev = kPrevSeed;
  int prev_found = 1;

  RangeEncoder enc(&out->bytes);
  Models m;
  GateMachine machine(V);  // runs on old ids

  auto emit = [&](uint32_t x, uint32_t y, uint32_t z) {
    out->triangles.push_back(out->new_from_old[x]);
    out->triangles.push_back(out->new_from_old[y]);
    out->triangles.push_back(out->new_from_old[z]);
    ++count;
  };

  while (count < T) {
    uint32_t g;
    if (!machine.PopOpen(&g)) {
      // Spec 4.6: seed = first triangle not yet coded, in input order, as given.
      while (visited[seed_cursor]) ++seed_cursor;
      uint32_t t = seed_cursor;
      visited[t] = 1;
      const uint32_t* v = &triangles[size_t(t) * 3];
      for (int k = 0; k < 3; ++k) {
        bool fresh = out->new_from_old[v[k]] == kNil;
        enc.Encode(&m.seed_fresh[k], fresh ? 1 : 0);
        if (fresh) {
          out->new_from_old[v[k]] = next_index++;
        } else {
          EncodeInteger(&enc, &m.seed_vertex, int32_t(next_index - 1 - out->new_from_old[v[k]]));
        }
      }
      emit(v[0], v[1], v[2]);
      if (!IsDegenerate(v[0], v[1], v[2])) machine.AddSeed(v[0], v[1], v[2]);
      prev = kPrevSeed;
      continue;
    }
    const uint32_t a = machine.gate(g).from, b = machine.gate(g).to;
    machine.Close(g);
    const uint32_t lo = first[b], hi = first[b + 1];
    uint32_t begin = uint32_t(std::lower_bound(half.begin() + lo, half.begin() + hi, a,
                                               [](const HalfEdge& h, uint32_t key) { return h.to < key; }) -
                              half.begin());
    for (int repeat = 0; count < T; repeat = 1) {
      // Skip the coded prefix of the b -> a run so that many copies of one triangle stay linear.
      while (begin < hi && half[begin].to == a && visited[half[begin].tri]) ++begin;
      Candidates cand = machine.Find(a, b);
      // The encoder's only freedom (spec 4.6): among the remaining triangles across the gate,
      // report the one whose third vertex is cheapest, in coding order: first right, first
      // left, new, second right, second left, explicit.
      auto rank_of = [&](uint32_t c) -> uint32_t {
        for (int r = 0; r < 2; ++r) if (cand.valid[r] && cand.vertex[r] == c) return uint32_t(r);
        if (out->new_from_old[c] == kNil) return 2;
        for (int r = 2; r < 4; ++r) if (cand.valid[r] && cand.vertex[r] == c) return uint32_t(r + 1);
        return 5;
      };
      uint32_t best = kNil, best_rank = 6;
      for (uint32_t i = begin; i < hi && half[i].to == a; ++i) {
        if (visited[half[i].tri]) continue;
        uint32_t rank = rank_of(half[i].third);
        if (rank < best_rank) {
          best_rank = rank;
          best = i;
        }
      }
      enc.Encode(&m.exists[repeat][repeat ? 1 : prev_found][cand.shape], best != kNil ? 1 : 0);
      if (!repeat) prev_found = best != kNil ? 1 : 0;
      if (best == kNil) break;
      const uint32_t c = half[best].third;
      visited[half[best].tri] = 1;
      // Symbol tree of spec 4.3: one bit per usable alternative until the chosen one.
      static const int kOrder[5] = {kSlotRight, kSlotLeft, -1, kSlotRight2, kSlotLeft2};
      int cls = kPrevExplicit;
      for (uint32_t k = 0; k < 5; ++k) {
        int s = kOrder[k];
        if (s < 0) {
          enc.Encode(&m.fresh[prev][cand.shape], best_rank == k ? 1 : 0);
        } else if (cand.valid[s]) {
          enc.Encode(SlotModel(&m, s, prev, cand.shape), best_rank == k ? 1 : 0);
        }
        if (best_rank == k) {
          cls = s < 0 ? kPrevNew : s == kSlotLeft ? kPrevLeft : s == kSlotRight
              ? (cand.shape == kShapeSame ? kPrevClose : kPrevRight) : kPrevDeep;
          break;
        }
      }
      if (cls == kPrevNew) out->new_from_old[c] = next_index++;
      if (cls == kPrevExplicit) {
        EncodeInteger(&enc, &m.explicit_vertex,
                      int32_t(int64_t(out->new_from_old[c]) - int64_t(out->new_from_old[a])));
      }
      emit(b, a, c);
      machine.Attach(cand, a, b, c);
      prev = cls;
    }
  }
  enc.Finish();

  // Unreferenced vertices last, in old order (spec 5).
  for (uint32_t v = 0; v < V; ++v) {
    if (out->new_from_old[v] == kNil) out->new_from_old[v] = next_index++;
  }
  return Status::Ok();
}

bool DecodeConnectivity(const uint8_t* data, size_t size, uint32_t vertex_count,
                        uint32_t triangle_count, std::vector<uint32_t>* triangles,
                        std::string* message) {
  auto fail = [&](const std::string& why) {
    if (message) *message = "connectivity: " + why;
    triangles->clear();
    return false;
  };
  triangles->clear();
  if (vertex_count > kConnectivityMaxVertices || triangle_count > kConnectivityMaxTriangles) {
    return fail("vertex or triangle count over the limits");
  }
  if (data == nullptr && size != 0) return fail("no data");
  static const uint8_t kEmpty = 0;
  RangeDecoder dec(data ? data : &kEmpty, size);
  const uint32_t V = vertex_count;
  const uint32_t T = triangle_count;
  // Memory follows what the payload actually decodes, not the counts of the HEADER: a short,
  // truncated or corrupt payload claiming 2^25 triangles and 2^24 vertices must fail before
  // allocating for them (threat model: a few hundred bytes took 0.7 s and 475 MB under ASan
  // when the whole output and the per-vertex lists were allocated up front; fuzz/README.md
  // F5). The output grows by doubling; the gate lists by one vertex per new vertex.
  triangles->reserve(std::min<size_t>(size_t(T), 1024 + 64 * size) * 3);
  uint32_t next_index = 0;
  uint32_t count = 0;
  int prev = kPrevSeed;
  int prev_found = 1;
  Models m;
  GateMachine machine(0);
  auto emit = [&](uint32_t x, uint32_t y, uint32_t z) {
    triangles->push_back(x);
    triangles->push_back(y);
    triangles->push_back(z);
    ++count;
  };

  auto cut = [&]() { return fail(dec.Truncated() ? "truncated stream" : "corrupt stream"); };

  while (count < T) {
    if (dec.Failed()) return cut();
    uint32_t g;
    if (!machine.PopOpen(&g)) {
      uint32_t v[3];
      for (int k = 0; k < 3; ++k) {
        if (dec.Decode(&m.seed_fresh[k])) {
          if (next_index >= V) return fail("seed vertex past the vertex count");
          v[k] = next_index++;
          machine.ReachOneMore();
        } else {
          int32_t d;
          if (!DecodeInteger(&dec, &m.seed_vertex, &d)) return cut();
          if (d < 0 || uint32_t(d) >= next_index) return fail("seed vertex reference out of range");
          v[k] = next_index - 1 - uint32_t(d);
        }
      }
      emit(v[0], v[1], v[2]);
      if (!IsDegenerate(v[0], v[1], v[2])) machine.AddSeed(v[0], v[1], v[2]);
      prev = kPrevSeed;
      continue;
    }
    const uint32_t a = machine.gate(g).from, b = machine.gate(g).to;
    machine.Close(g);
    for (int repeat = 0; count < T; repeat = 1) {
      Candidates cand = machine.Find(a, b);
      int found = dec.Decode(&m.exists[repeat][repeat ? 1 : prev_found][cand.shape]);
      if (!repeat) prev_found = found;
      if (!found) break;
      // Symbol tree of spec 4.3, in the order the encoder ranks the alternatives.
      static const int kOrder[5] = {kSlotRight, kSlotLeft, -1, kSlotRight2, kSlotLeft2};
      uint32_t c = kNil;
      int cls = kPrevExplicit;
      for (int k = 0; k < 5; ++k) {
        int s = kOrder[k];
        if (s < 0) {
          if (dec.Decode(&m.fresh[prev][cand.shape])) {
            if (next_index >= V) return fail("new vertex past the vertex count");
            c = next_index++;
            machine.ReachOneMore();
            cls = kPrevNew;
            break;
          }
        } else if (cand.valid[s] && dec.Decode(SlotModel(&m, s, prev, cand.shape))) {
          c = cand.vertex[s];
          cls = s == kSlotLeft ? kPrevLeft : s == kSlotRight
              ? (cand.shape == kShapeSame ? kPrevClose : kPrevRight) : kPrevDeep;
          break;
        }
      }
      if (cls == kPrevExplicit) {
        int32_t d;
        if (!DecodeInteger(&dec, &m.explicit_vertex, &d)) return cut();
        int64_t x = int64_t(a) + d;
        if (x < 0 || x >= int64_t(next_index)) return fail("explicit vertex out of range");
        c = uint32_t(x);
        // Spec 4.3: an explicit vertex is never a gate end nor a usable candidate (the encoder
        // would have used the shorter symbol), so such a stream is invalid.
        bool named = c == a || c == b;
        for (int s = 0; s < kSlotCount; ++s) named = named || (cand.valid[s] && cand.vertex[s] == c);
        if (named) return fail("explicit vertex that a shorter symbol names");
      }
      emit(b, a, c);
      machine.Attach(cand, a, b, c);
      prev = cls;
    }
  }
  if (!dec.AtExactEnd()) {
    if (dec.Failed()) return cut();
    return fail("bytes left over after the last triangle");
  }
  return true;
}

}  // namespace morphpack
