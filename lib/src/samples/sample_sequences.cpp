// Generated sample sequences (morphpack/samples.hpp): closed, open, multi-component and
// non-manifold surfaces with smooth animations, for the quick start, tests and fuzz seeds.
#include "morphpack/samples.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <utility>
#include <vector>

namespace morphpack {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 Cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 Normalized(V3 a) { return (1.0 / std::sqrt(Dot(a, a))) * a; }

// Rotation of p about unit axis k by angle a (Rodrigues).
V3 Rotate(V3 p, V3 k, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return c * p + s * Cross(k, p) + ((1 - c) * Dot(k, p)) * k;
}

// Rotation that takes unit vector `from` to unit vector `to`, applied to p.
V3 RotateFromTo(V3 p, V3 from, V3 to) {
  V3 axis = Cross(from, to);
  const double s = std::sqrt(Dot(axis, axis));
  const double c = Dot(from, to);
  if (s < 1e-12) {
    if (c > 0) return p;
    // Opposite: rotate by pi about any axis perpendicular to `from`.
    V3 perp = std::fabs(from.x) < 0.9 ? Cross(from, {1, 0, 0}) : Cross(from, {0, 1, 0});
    return Rotate(p, Normalized(perp), kPi);
  }
  return Rotate(p, (1.0 / s) * axis, std::atan2(s, c));
}

struct Surface {
  std::vector<V3> p;
  std::vector<uint32_t> tri;
};

void Append(Surface* dst, const Surface& src) {
  const uint32_t base = static_cast<uint32_t>(dst->p.size());
  dst->p.insert(dst->p.end(), src.p.begin(), src.p.end());
  for (uint32_t i : src.tri) dst->tri.push_back(base + i);
}

// A geodesic sphere of radius 1: each icosahedron face split into n^2 triangles, points
// projected on the sphere, shared edge points welded (exact integer keys). CCW seen from
// outside. 10 n^2 + 2 vertices, 20 n^2 triangles.
Surface GeodesicSphere(uint32_t n) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const V3 ico[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const uint32_t faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  Surface s;
  // Key: up to three (icosahedron vertex, weight) pairs with weight > 0, sorted by vertex.
  std::map<std::array<uint32_t, 6>, uint32_t> index_of;
  std::vector<uint32_t> grid;
  for (const auto& f : faces) {
    grid.assign(size_t(n + 1) * (n + 1), 0);
    for (uint32_t i = 0; i <= n; ++i) {
      for (uint32_t j = 0; i + j <= n; ++j) {
        std::array<std::pair<uint32_t, uint32_t>, 3> w = {
            {{f[0], n - i - j}, {f[1], i}, {f[2], j}}};
        std::sort(w.begin(), w.end());
        std::array<uint32_t, 6> key{};
        size_t k = 0;
        for (const auto& pr : w) {
          if (pr.second == 0) continue;
          key[k++] = pr.first + 1;
          key[k++] = pr.second;
        }
        auto ins = index_of.emplace(key, static_cast<uint32_t>(s.p.size()));
        if (ins.second) {
          V3 q = double(n - i - j) * ico[f[0]] + double(i) * ico[f[1]] + double(j) * ico[f[2]];
          s.p.push_back(Normalized(q));
        }
        grid[size_t(i) * (n + 1) + j] = ins.first->second;
      }
    }
    auto g = [&](uint32_t i, uint32_t j) { return grid[size_t(i) * (n + 1) + j]; };
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t j = 0; i + j < n; ++j) {
        s.tri.insert(s.tri.end(), {g(i, j), g(i + 1, j), g(i, j + 1)});
        if (i + j + 1 < n) s.tri.insert(s.tri.end(), {g(i + 1, j), g(i + 1, j + 1), g(i, j + 1)});
      }
    }
  }
  return s;
}

// A torus around the z axis (major radius R, minor r), nu x nv quads, CCW seen from outside.
Surface Torus(uint32_t nu, uint32_t nv, double R, double r) {
  Surface s;
  for (uint32_t i = 0; i < nu; ++i) {
    const double u = 2 * kPi * i / nu;
    for (uint32_t j = 0; j < nv; ++j) {
      const double v = 2 * kPi * j / nv;
      s.p.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                     r * std::sin(v)});
    }
  }
  auto id = [&](uint32_t i, uint32_t j) { return (i % nu) * nv + (j % nv); };
  for (uint32_t i = 0; i < nu; ++i) {
    for (uint32_t j = 0; j < nv; ++j) {
      s.tri.insert(s.tri.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
      s.tri.insert(s.tri.end(), {id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return s;
}

// A flat (n+1) x (n+1) grid over [-1, 1]^2 in the xz plane, CCW seen from +y.
Surface Sheet(uint32_t n) {
  Surface s;
  for (uint32_t i = 0; i <= n; ++i) {
    for (uint32_t j = 0; j <= n; ++j) {
      s.p.push_back({-1.0 + 2.0 * i / n, 0.0, -1.0 + 2.0 * j / n});
    }
  }
  auto id = [&](uint32_t i, uint32_t j) { return i * (n + 1) + j; };
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = 0; j < n; ++j) {
      s.tri.insert(s.tri.end(), {id(i, j), id(i, j + 1), id(i + 1, j)});
      s.tri.insert(s.tri.end(), {id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)});
    }
  }
  return s;
}

// Frame time: 48 frames per 2 pi, so the slowest modes (0.3 t) cycle in 160 frames; it does
// not depend on the number of frames requested (so the first frames of a short sequence equal those of a long one).
double FrameTime(uint32_t f) { return 2.0 * kPi * f / 48.0; }

V3 DeformBlob(V3 p0, double t) {
  V3 p = {p0.x, 1.3 * p0.y, p0.z};
  // Radial modes: a travelling wave (two spatial modes in time), a pulsing ellipsoid mode and
  // a small high-frequency detail.
  const double r = 1.0 + 0.12 * std::sin(3.0 * p0.x + 2.0 * p0.y - t) +
                   0.08 * std::sin(0.7 * t) * (p0.x * p0.x - p0.z * p0.z) +
                   0.004 * std::sin(11.0 * p0.x + 7.0 * p0.y + 5.0 * p0.z - 2.1 * t);
  p = r * p;
  // A bend: rotation about z by an angle proportional to the height.
  const double bend = 0.35 * std::sin(0.5 * t) * p.y;
  p = {p.x * std::cos(bend) - p.y * std::sin(bend), p.x * std::sin(bend) + p.y * std::cos(bend),
       p.z};
  // A translation.
  return p + V3{0.4 * std::sin(0.3 * t), 0.1 * std::sin(0.6 * t), 0.2 * std::cos(0.3 * t)};
}

V3 DeformSheet(V3 p0, double t) {
  const double x = p0.x, z = p0.z;
  const double reach = 0.5 + 0.5 * x;  // 0 at the x = -1 edge, 1 at the x = +1 edge
  const double droop = 1.0 - std::cos(0.5 * t);
  const double y = 0.18 * std::sin(2.2 * x - t) * (0.6 + 0.4 * z) +
                   0.07 * std::cos(3.1 * z - 1.3 * t) * reach +
                   0.01 * std::sin(9.0 * x + 7.0 * z - 2.5 * t) - 0.25 * droop * reach * reach;
  return {x - 0.06 * droop * reach * reach, y, z + 0.03 * std::sin(0.8 * t) * reach};
}

DynamicMesh Animate(const Surface& s, uint32_t frames,
                    const std::vector<uint8_t>& group,
                    V3 (*deform)(V3 p0, uint8_t group, double t)) {
  DynamicMesh m;
  m.vertex_count = static_cast<uint32_t>(s.p.size());
  m.frame_count = frames;
  m.triangles = s.tri;
  m.positions.resize(size_t(m.vertex_count) * frames * 3);
  for (uint32_t f = 0; f < frames; ++f) {
    const double t = FrameTime(f);
    float* out = m.frame(f);
    for (uint32_t v = 0; v < m.vertex_count; ++v) {
      V3 q = deform(s.p[v], group.empty() ? 0 : group[v], t);
      out[3 * v] = static_cast<float>(q.x);
      out[3 * v + 1] = static_cast<float>(q.y);
      out[3 * v + 2] = static_cast<float>(q.z);
    }
  }
  return m;
}

// Components: group 0 = sphere at (-1.3, 0, 0) squashing and bobbing, group 1 = torus at the
// origin tumbling, group 2 = small sphere orbiting at (1.3, 0, 0).
V3 DeformComponents(V3 p0, uint8_t g, double t) {
  switch (g) {
    case 0: {
      const double sq = 1.0 + 0.15 * std::sin(t);
      V3 p = {0.5 * p0.x / std::sqrt(sq), 0.5 * p0.y * sq, 0.5 * p0.z / std::sqrt(sq)};
      p = p + V3{0.0, 0.003 * std::sin(9.0 * p0.x + 7.0 * p0.z - 2.0 * t), 0.0};
      return p + V3{-1.3, 0.3 * std::sin(0.8 * t), 0.0};
    }
    case 1: {
      V3 p = Rotate(p0, {1, 0, 0}, 0.6 * std::sin(0.4 * t));
      p = Rotate(p, {0, 1, 0}, 0.25 * t);
      return p + V3{0.0, 0.0, 0.1 * std::sin(0.5 * t)};
    }
    default: {
      V3 p = (0.3 * (1.0 + 0.05 * std::sin(1.7 * t + 3.0 * p0.y))) * p0;
      const double a = 0.5 * t;
      return p + V3{1.3 + 0.25 * std::cos(a), 0.25 * std::sin(a), 0.2 * std::sin(0.5 * a)};
    }
  }
}

// Non-manifold: group 0 = sphere 1 (centre (-0.5, 0, 0)), group 1 = sphere 2 (centre (0.5,
// 0, 0)); they share the vertex at the origin, which stays fixed (hinge). Group 2 = the tip
// of the fin triangle on an edge of sphere 1.
V3 DeformNonManifold(V3 p0, uint8_t g, double t) {
  const double hinge = 0.4 * std::sin(0.5 * t);
  // Pulsation that vanishes at the shared vertex (the origin): scale about the sphere centre
  // by a factor that is 1 at the origin.
  auto pulse = [&](V3 p, V3 c, double phase) {
    const double d2 = Dot(p, p);  // |p - shared|^2, at most 1
    const double s = 1.0 + 0.12 * std::sin(t + phase) * d2;
    return c + s * (p - c);
  };
  switch (g) {
    case 0:
      return Rotate(pulse(p0, {-0.5, 0, 0}, 0.0), {0, 0, 1}, -hinge);
    case 1:
      return Rotate(pulse(p0, {0.5, 0, 0}, 1.3), {0, 0, 1}, hinge);
    default: {
      V3 p = p0 + V3{0.0, 0.1 * std::sin(1.1 * t), 0.1 * std::cos(1.1 * t)};
      return Rotate(pulse(p, {-0.5, 0, 0}, 0.0), {0, 0, 1}, -hinge);
    }
  }
}

}  // namespace

DynamicMesh MakeSampleSequence(SampleShape shape, uint32_t resolution, uint32_t frames) {
  const uint32_t res = std::max<uint32_t>(resolution, 2);
  switch (shape) {
    case SampleShape::kBlob: {
      // A geodesic sphere (closed, genus 0): resolution 16 gives 642 vertices.
      Surface s = GeodesicSphere(std::max<uint32_t>(1, res / 2));
      return Animate(s, frames, {}, [](V3 p, uint8_t, double t) { return DeformBlob(p, t); });
    }
    case SampleShape::kSheet: {
      // (res + 1)^2 vertices, open boundary of 4 res edges.
      Surface s = Sheet(res);
      return Animate(s, frames, {}, [](V3 p, uint8_t, double t) { return DeformSheet(p, t); });
    }
    case SampleShape::kComponents: {
      // Three closed components: two geodesic spheres and a torus (genus 1).
      Surface all;
      std::vector<uint8_t> group;
      Surface a = GeodesicSphere(std::max<uint32_t>(1, res / 4));
      Surface torus = Torus(std::max<uint32_t>(6, res), std::max<uint32_t>(3, res / 2), 0.5, 0.18);
      Surface b = GeodesicSphere(std::max<uint32_t>(1, res / 5));
      Append(&all, a);
      group.resize(all.p.size(), 0);
      Append(&all, torus);
      group.resize(all.p.size(), 1);
      Append(&all, b);
      group.resize(all.p.size(), 2);
      return Animate(all, frames, group, DeformComponents);
    }
    case SampleShape::kNonManifold:
    default: {
      // Two closed geodesic spheres of radius 0.5 touching at one shared vertex (the origin):
      // a non-manifold vertex whose neighbourhood is two disks. Plus a "fin": one extra
      // triangle on an edge of sphere 1 far from the contact, so that edge has three
      // triangles (a non-manifold edge).
      const Surface unit = GeodesicSphere(std::max<uint32_t>(1, res / 4));
      const V3 d0 = unit.p[0];
      Surface all;
      for (const V3& q : unit.p) all.p.push_back(V3{-0.5, 0, 0} + 0.5 * RotateFromTo(q, d0, {1, 0, 0}));
      all.tri = unit.tri;
      std::vector<uint8_t> group(all.p.size(), 0);
      const uint32_t shared = 0;  // sphere 1's vertex 0 is at the origin
      const uint32_t n1 = static_cast<uint32_t>(all.p.size());
      // Sphere 2 without its vertex 0 (the one at the origin), which is replaced by `shared`.
      for (size_t v = 1; v < unit.p.size(); ++v) {
        all.p.push_back(V3{0.5, 0, 0} + 0.5 * RotateFromTo(unit.p[v], d0, {-1, 0, 0}));
        group.push_back(1);
      }
      for (uint32_t i : unit.tri) all.tri.push_back(i == 0 ? shared : n1 + i - 1);
      // The fin: on the first edge of a triangle around sphere 1's far pole (its vertex
      // opposite the contact, at x = -1), pointing away from the sphere.
      uint32_t pole = 0;
      for (uint32_t v = 0; v < n1; ++v) {
        if (all.p[v].x < all.p[pole].x) pole = v;
      }
      for (size_t t = 0; t < unit.tri.size(); t += 3) {
        const uint32_t* tr = &unit.tri[t];
        int k = tr[0] == pole ? 0 : tr[1] == pole ? 1 : tr[2] == pole ? 2 : -1;
        if (k < 0) continue;
        const uint32_t a = tr[k], b = tr[(k + 1) % 3];
        const V3 mid = 0.5 * (all.p[a] + all.p[b]);
        const uint32_t tip = static_cast<uint32_t>(all.p.size());
        all.p.push_back(mid + V3{-0.35, 0.0, 0.1});
        group.push_back(2);
        all.tri.insert(all.tri.end(), {b, a, tip});
        break;
      }
      return Animate(all, frames, group, DeformNonManifold);
    }
  }
}

}  // namespace morphpack
