#include "decimation/decimation_encoder.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "coding/grouping_shared.h"

namespace morphpack {

namespace {

struct Vec3 {
  double x, y, z;
};
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 Cross(const Vec3& a, const Vec3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double Norm(const Vec3& a) { return std::sqrt(Dot(a, a)); }

Vec3 Position(const float* frame0, uint32_t v) {
  return {frame0[3 * size_t(v)], frame0[3 * size_t(v) + 1], frame0[3 * size_t(v) + 2]};
}

// Paper section 4: on the first frame, no new triangle may face against the average normal
// of the removed ones, and none may have a corner angle under min_angle.
bool GeometryAcceptable(const DecimationMesh& mesh, uint32_t v, const RemovalPlan& plan, const float* frame0,
                        double min_angle) {
  Vec3 hole{0, 0, 0};
  for (uint32_t t : mesh.Incident(v)) {
    const Triangle& tri = mesh.triangle(t);
    Vec3 n = Cross(Sub(Position(frame0, tri[1]), Position(frame0, tri[0])),
                   Sub(Position(frame0, tri[2]), Position(frame0, tri[0])));
    double len = Norm(n);
    if (len > 0) hole = {hole.x + n.x / len, hole.y + n.y / len, hole.z + n.z / len};
  }
  if (Norm(hole) <= 0) return false;
  const double cos_limit = std::cos(min_angle);
  for (const Triangle& tri : plan.fill) {
    Vec3 p[3] = {Position(frame0, tri[0]), Position(frame0, tri[1]), Position(frame0, tri[2])};
    Vec3 n = Cross(Sub(p[1], p[0]), Sub(p[2], p[0]));
    if (!(Norm(n) > 0) || Dot(n, hole) <= 0) return false;
    for (int c = 0; c < 3; ++c) {
      Vec3 e1 = Sub(p[(c + 1) % 3], p[c]), e2 = Sub(p[(c + 2) % 3], p[c]);
      double l1 = Norm(e1), l2 = Norm(e2);
      if (!(l1 > 0 && l2 > 0)) return false;
      if (Dot(e1, e2) / (l1 * l2) > cos_limit) return false;  // angle below min_angle
    }
  }
  return true;
}

}  // namespace

DecimationResult Decimate(uint32_t vertex_count, const std::vector<uint32_t>& triangles, const float* features,
                          uint32_t feature_dim, const float* frame0, const DecimationOptions& options) {
  DecimationResult result;
  DecimationMesh mesh(vertex_count, triangles.data(), triangles.size() / 3);
  std::vector<uint8_t> selected(vertex_count, 0), locked(vertex_count, 0);
  RemovalPlan plan;
  std::vector<std::pair<double, uint32_t>> queue;
  uint32_t alive = vertex_count;
  for (uint32_t step = 1; step <= options.max_steps; ++step) {
    // 1. Costs: squared NA prediction error of the feature vector (the paper's priority).
    queue.clear();
    for (uint32_t v = 0; v < vertex_count; ++v) {
      if (!mesh.VertexAlive(v) || !mesh.PlanRemoval(v, &plan)) continue;
      const float* fv = features + size_t(v) * feature_dim;
      double cost = 0;
      for (uint32_t d = 0; d < feature_dim; ++d) {
        double avg = 0;
        for (uint32_t u : plan.cycle) avg += features[size_t(u) * feature_dim + d];
        avg /= double(plan.cycle.size());
        cost += (fv[d] - avg) * (fv[d] - avg);
      }
      queue.push_back({cost, v});
    }
    std::sort(queue.begin(), queue.end());
    queue.resize(size_t(std::ceil(options.queue_fraction * double(queue.size()))));
    // 2. Greedy selection from the head of the queue with neighbour locking (steps 2-7).
    std::fill(selected.begin(), selected.end(), 0);
    std::fill(locked.begin(), locked.end(), 0);
    for (const auto& entry : queue) {
      uint32_t v = entry.second;
      if (locked[v]) continue;
      if (!mesh.PlanRemoval(v, &plan) || !GeometryAcceptable(mesh, v, plan, frame0, options.min_angle)) continue;
      selected[v] = 1;
      for (uint32_t u : plan.cycle) locked[u] = 1;
    }
    // 3. The canonical replay the decoder will run; a selected vertex whose hole, in this
    //    order, fails the checks simply stays.
    LevelRecord record;
    record.link_offsets.push_back(0);
    std::vector<std::pair<uint8_t, uint8_t>> decisions;
    RunDecimationStep(&mesh, step,
                      [&](uint32_t v, const RemovalPlan& p) -> int {
                        int bit = selected[v] && GeometryAcceptable(mesh, v, p, frame0, options.min_angle) ? 1 : 0;
                        decisions.push_back({uint8_t(GroupingContext(step, p.cycle.size())), uint8_t(bit)});
                        return bit;
                      },
                      &record);
    if (record.vertices.empty()) break;
    alive -= uint32_t(record.vertices.size());
    result.levels.push_back(std::move(record));
    result.decisions.push_back(std::move(decisions));
    result.steps = step;
    if (double(result.levels.back().vertices.size()) < options.min_step_fraction * double(alive)) break;
  }
  return result;
}

void ReplayDecimation(DecimationMesh* mesh, const DecimationResult& result, uint32_t steps) {
  for (uint32_t s = 1; s <= steps; ++s) {
    const auto& removed = result.levels[s - 1].vertices;
    size_t next = 0;
    LevelRecord scratch;
    scratch.link_offsets.push_back(0);
    RunDecimationStep(mesh, s,
                      [&](uint32_t v, const RemovalPlan&) -> int {
                        bool hit = next < removed.size() && removed[next] == v;
                        if (hit) ++next;
                        return hit ? 1 : 0;
                      },
                      &scratch);
  }
}

}  // namespace morphpack
