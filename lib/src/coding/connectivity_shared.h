// Lossless coding of a mesh's triangle list (spec/connectivity.md).
//
// A gate-driven traversal in the family of Rossignac's Edgebreaker and the Gumhold-Strasser
// cut-border machine: the decoder keeps the open half-edges ("gates") of the triangles decoded
// so far; for each gate one adaptive bit says whether a further triangle lies across it, and a
// short symbol names its third vertex (a new vertex, the vertex of the open gate leaving the
// gate's end or entering its start, or an explicit earlier vertex). Whatever the traversal does
// not reach (other components, degenerate triangles, the extra sheets of non-manifold edges) is
// coded as a "seed" triangle with explicit vertices, so any triangle list round-trips.
//
// This header holds what both halves share (connectivity_encoder.h, connectivity_decoder.h);
// it needs only the C++ standard library and the range coder's models.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "entropy/bit_model.h"

namespace morphpack {

// Limits the decoder trusts the caller to have checked (spec/connectivity.md section 2).
constexpr uint32_t kConnectivityMaxVertices = 1u << 24;
constexpr uint32_t kConnectivityMaxTriangles = 1u << 25;

// The gate machine and the context models (spec/connectivity.md sections 3, 4), run alike by
// connectivity_encoder.cpp and connectivity_decoder.cpp.
namespace connectivity {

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
inline BitModel* SlotModel(Models* m, int s, int prev, int shape) {
  return s < kSlotRight2 ? &m->slot[s][prev][shape] : &m->deep[s - kSlotRight2];
}

inline bool IsDegenerate(uint32_t x, uint32_t y, uint32_t z) { return x == y || y == z || z == x; }

}  // namespace connectivity

}  // namespace morphpack
