// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/sim/coverage_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace flyco::hal::sim {
namespace {

using V3 = std::array<double, 3>;
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const V3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
V3 to_v3(const std::array<float, 3>& f) { return {f[0], f[1], f[2]}; }

}  // namespace

CoverageEvaluator::CoverageEvaluator(const World& world, std::uint32_t target_id, CoverageConfig config)
    : world_(world), target_id_(target_id), config_(config) {
  if (const WorldObject* target = world.object(target_id); target != nullptr) sample(target->mesh);
}

// target_id_ 0: no world triangle is the samples' own, so a sample counts as in sight when the
// first surface on the way is no nearer than the sample itself.
CoverageEvaluator::CoverageEvaluator(const World& world, const TriangleMesh& surface, CoverageConfig config)
    : world_(world), target_id_(0), config_(config) {
  sample(surface);
}

void CoverageEvaluator::sample(const TriangleMesh& m) {
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    const V3 a = to_v3(m.vertices[m.triangles[t][0]]);
    const V3 ab = sub(to_v3(m.vertices[m.triangles[t][1]]), a);
    const V3 ac = sub(to_v3(m.vertices[m.triangles[t][2]]), a);
    const V3 n = cross(ab, ac);
    const double area = 0.5 * norm(n);
    if (area <= 0) continue;
    const std::array<float, 3> unit{float(n[0] / (2 * area)), float(n[1] / (2 * area)), float(n[2] / (2 * area))};
    // Split the triangle into n^2 congruent sub-triangles of about half a grid cell each and
    // take their centroids: area-weighted, deterministic, and no sample off the surface.
    const int k = std::max(1, int(std::ceil(std::sqrt(2.0 * area) / config_.grid)));
    const float sub_area = float(area / (double(k) * k));
    auto add = [&](double u, double v) {
      SurfaceSample s;
      s.position = {float(a[0] + u * ab[0] + v * ac[0]), float(a[1] + u * ab[1] + v * ac[1]),
                    float(a[2] + u * ab[2] + v * ac[2])};
      s.normal = unit;
      s.area = sub_area;
      s.triangle = t;
      samples_.push_back(s);
    };
    for (int i = 0; i < k; ++i) {
      for (int j = 0; i + j < k; ++j) {
        add((i + 1.0 / 3) / k, (j + 1.0 / 3) / k);
        if (i + j < k - 1) add((i + 2.0 / 3) / k, (j + 2.0 / 3) / k);
      }
    }
    total_area_ += area;
  }
  build_cells();
}

void CoverageEvaluator::build_cells() {
  // Cells of the grid the paper voxelises on, keyed by their integer coordinates (21 bits
  // each: +-52 km at 0.05 m), numbered densely in sample order.
  std::unordered_map<std::uint64_t, std::uint32_t> index;
  index.reserve(samples_.size());
  const auto key = [&](const std::array<float, 3>& p) {
    std::uint64_t k = 0;
    for (int a = 0; a < 3; ++a) k = (k << 21) | (std::uint64_t(std::int64_t(std::floor(p[a] / config_.grid)) + (1 << 20)) & 0x1FFFFF);
    return k;
  };
  for (SurfaceSample& s : samples_) s.cell = index.try_emplace(key(s.position), std::uint32_t(index.size())).first->second;
  cell_views_.assign(index.size(), 0);
  cell_last_view_.assign(index.size(), 0);
  cells_recalled_ = 0;
}

std::size_t CoverageEvaluator::observe(const SensorPose& pose, const CameraIntrinsics& K) {
  const auto& R = pose.rotation;  // columns: optical x, y, z in the world
  const double cos_limit = std::cos(config_.max_incidence_deg * M_PI / 180.0);
  const auto needed = std::uint16_t(std::max(1, config_.min_views));
  ++view_number_;
  candidates_.clear();
  rays_.clear();
  for (std::uint32_t i = 0; i < samples_.size(); ++i) {
    const SurfaceSample& s = samples_[i];
    if (s.observed && cell_views_[s.cell] >= needed) continue;
    const V3 d{s.position[0] - pose.position.x, s.position[1] - pose.position.y, s.position[2] - pose.position.z};
    const double dist = norm(d);
    if (dist > config_.max_range || dist < 1e-3) continue;
    // Into the optical frame: R^T d.
    const double xc = R[0] * d[0] + R[3] * d[1] + R[6] * d[2];
    const double yc = R[1] * d[0] + R[4] * d[1] + R[7] * d[2];
    const double zc = R[2] * d[0] + R[5] * d[1] + R[8] * d[2];
    if (zc <= 0.05) continue;
    const double u = K.fx * xc / zc + K.cx, v = K.fy * yc / zc + K.cy;
    if (u < 0 || v < 0 || u > K.width - 1 || v > K.height - 1) continue;
    const double cos_inc = std::abs(d[0] * s.normal[0] + d[1] * s.normal[1] + d[2] * s.normal[2]) / dist;
    if (cos_inc < cos_limit) continue;
    Ray r;
    r.origin = {float(pose.position.x), float(pose.position.y), float(pose.position.z)};
    r.direction = {float(d[0] / dist), float(d[1] / dist), float(d[2] / dist)};
    r.t_max = float(dist + 0.05);
    rays_.push_back(r);
    candidates_.push_back(i);
  }
  hits_.resize(rays_.size());
  world_.cast(rays_, hits_);
  std::size_t newly = 0;
  for (std::size_t k = 0; k < candidates_.size(); ++k) {
    SurfaceSample& s = samples_[candidates_[k]];
    const RayHit& h = hits_[k];
    // In sight when the first surface on the way is the sample's own (a 2 cm tolerance absorbs
    // float error at grazing angles).
    const float dist = rays_[k].t_max - 0.05F;
    const bool own = h.object_id == target_id_ && h.triangle == s.triangle;
    if (!(h.object_id == 0 || own || h.distance >= dist - 0.02F)) continue;
    if (!s.observed && ++s.views >= needed) {
      s.observed = true;
      observed_area_ += s.area;
      ++newly;
    }
    if (cell_last_view_[s.cell] != view_number_ && cell_views_[s.cell] < needed) {  // each view counts once per cell
      cell_last_view_[s.cell] = view_number_;
      if (++cell_views_[s.cell] == needed) ++cells_recalled_;
    }
  }
  return newly;
}

}  // namespace flyco::hal::sim
