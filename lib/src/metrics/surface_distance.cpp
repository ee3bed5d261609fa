// RMS surface-to-surface distance, Metro style (Cignoni et al.), with CGAL's AABB tree.
//
// Per frame, each surface is sampled area-uniformly and deterministically: kSamples points
// are shared out among the triangles in proportion to their area (error diffusion of the
// fractional parts, so the total is exact), and the points of a triangle come from a
// 2D low-discrepancy sequence (R2) folded into the triangle. For every sample the distance to
// the other surface is found with a closest-point query on an AABB tree of that surface.
// With area-uniform samples, the plain mean of d^2 is the area-weighted mean, so
// RMS(A -> B) = sqrt(mean d^2).
//
// Symmetric value: the MAX of the two directions, max(RMS(A -> B), RMS(B -> A)), as Metro's
// symmetric (Hausdorff-like) figure. The per-frame values are averaged over frames.
//
// When both surfaces have the same triangle list (the codec's case), the sample of triangle t
// of A is queried with the same barycentric point of triangle t of B as the hint, which gives
// the tree search a tight first bound and makes it several times faster.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "morphpack/metrics.hpp"

#ifdef MORPHPACK_HAVE_CGAL
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#endif

namespace morphpack {
namespace detail {

#ifdef MORPHPACK_HAVE_CGAL
namespace {

using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using TriIter = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriIter>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

constexpr uint32_t kSamples = 10000;  // samples per surface and frame (~4 us per query)

struct Sample {
  uint32_t triangle;  // index into the mesh's triangle list
  double u, v;        // barycentric weights of corners 1 and 2
};

// The sample set of one surface (depends on its triangle areas, so on the frame).
void SampleSurface(const float* pos, const std::vector<uint32_t>& tris, std::vector<Sample>* out) {
  out->clear();
  const size_t nt = tris.size() / 3;
  std::vector<double> area(nt);
  double total = 0.0;
  for (size_t t = 0; t < nt; ++t) {
    const float* a = pos + 3 * size_t(tris[3 * t]);
    const float* b = pos + 3 * size_t(tris[3 * t + 1]);
    const float* c = pos + 3 * size_t(tris[3 * t + 2]);
    const double e1[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double e2[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    area[t] = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    total += area[t];
  }
  if (!(total > 0.0)) return;
  out->reserve(kSamples + 1);
  // R2 sequence (Roberts): fractional parts of g * (1/phi2, 1/phi2^2), phi2 the plastic number.
  const double a1 = 0.7548776662466927, a2 = 0.5698402909980532;
  double carry = 0.0;
  uint64_t g = 0;
  for (size_t t = 0; t < nt; ++t) {
    const double want = carry + kSamples * area[t] / total;
    const uint32_t count = static_cast<uint32_t>(want);
    carry = want - count;
    for (uint32_t k = 0; k < count; ++k, ++g) {
      double u = std::fmod(0.5 + a1 * double(g), 1.0);
      double v = std::fmod(0.5 + a2 * double(g), 1.0);
      if (u + v > 1.0) {
        u = 1.0 - u;
        v = 1.0 - v;
      }
      out->push_back({static_cast<uint32_t>(t), u, v});
    }
  }
}

Point At(const float* pos, const std::vector<uint32_t>& tris, const Sample& s) {
  const float* a = pos + 3 * size_t(tris[3 * size_t(s.triangle)]);
  const float* b = pos + 3 * size_t(tris[3 * size_t(s.triangle) + 1]);
  const float* c = pos + 3 * size_t(tris[3 * size_t(s.triangle) + 2]);
  const double w = 1.0 - s.u - s.v;
  return Point(w * a[0] + s.u * b[0] + s.v * c[0], w * a[1] + s.u * b[1] + s.v * c[1],
               w * a[2] + s.u * b[2] + s.v * c[2]);
}

// The non-degenerate triangles of a surface, and for each mesh triangle its position in that
// list (or -1 if degenerate).
struct SurfaceTree {
  std::vector<Triangle> triangles;
  std::vector<int64_t> slot;
  Tree tree;

  // `accelerate`: build CGAL's internal KD-tree for unhinted queries (not needed with hints).
  void Build(const float* pos, const std::vector<uint32_t>& tris, bool accelerate) {
    const size_t nt = tris.size() / 3;
    triangles.clear();
    slot.assign(nt, -1);
    for (size_t t = 0; t < nt; ++t) {
      auto p = [&](int k) {
        const float* q = pos + 3 * size_t(tris[3 * t + k]);
        return Point(q[0], q[1], q[2]);
      };
      Triangle tri(p(0), p(1), p(2));
      if (tri.is_degenerate()) continue;
      slot[t] = static_cast<int64_t>(triangles.size());
      triangles.push_back(tri);
    }
    tree.clear();  // (also resets the KD-tree setting)
    tree.insert(triangles.begin(), triangles.end());
    tree.build();
    if (accelerate) {
      tree.accelerate_distance_queries();
    } else {
      tree.do_not_accelerate_distance_queries();
    }
  }
};

// RMS of the distances from the samples of surface A to surface B. `same_connectivity`: A and
// B have the same triangle list, so the corresponding point of B is a hint.
double DirectedRms(const float* pa, const std::vector<uint32_t>& ta, const float* pb,
                   const std::vector<uint32_t>& tb, SurfaceTree* b_tree, bool same_connectivity,
                   std::vector<Sample>* samples) {
  SampleSurface(pa, ta, samples);
  if (samples->empty()) return -1.0;
  double sum = 0.0;
  const bool use_hint = same_connectivity;
  for (const Sample& s : *samples) {
    const Point q = At(pa, ta, s);
    Point c;
    const int64_t slot = use_hint ? b_tree->slot[s.triangle] : -1;
    if (slot >= 0) {
      const Tree::Point_and_primitive_id hint(At(pb, tb, s), b_tree->triangles.begin() + slot);
      c = b_tree->tree.closest_point_and_primitive(q, hint).first;
    } else {
      c = b_tree->tree.closest_point(q);
    }
    sum += CGAL::squared_distance(q, c);
  }
  return std::sqrt(sum / double(samples->size()));
}

}  // namespace

double RmsSurfaceDistance(const DynamicMesh& original, const DynamicMesh& decoded) {
  const std::vector<uint32_t>& ta = original.triangles;
  const std::vector<uint32_t>& tb = decoded.triangles;
  for (const DynamicMesh* m : {&original, &decoded}) {
    if (m->triangles.empty() || m->triangles.size() % 3 != 0) return -1.0;
    for (uint32_t i : m->triangles) {
      if (i >= m->vertex_count) return -1.0;
    }
  }
  const bool same = ta == tb;
  SurfaceTree tree_a, tree_b;
  std::vector<Sample> samples;
  double total = 0.0;
  for (uint32_t f = 0; f < original.frame_count; ++f) {
    const float* pa = original.frame(f);
    const float* pb = decoded.frame(f);
    tree_a.Build(pa, ta, !same);
    tree_b.Build(pb, tb, !same);
    if (tree_a.triangles.empty() || tree_b.triangles.empty()) return -1.0;
    const double ab = DirectedRms(pa, ta, pb, tb, &tree_b, same, &samples);
    const double ba = DirectedRms(pb, tb, pa, ta, &tree_a, same, &samples);
    if (ab < 0.0 || ba < 0.0) return -1.0;
    total += std::max(ab, ba);
  }
  return total / original.frame_count;
}

#else  // !MORPHPACK_HAVE_CGAL

double RmsSurfaceDistance(const DynamicMesh&, const DynamicMesh&) { return -1.0; }

#endif

}  // namespace detail
}  // namespace morphpack
