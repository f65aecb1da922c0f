// SPDX-License-Identifier: Apache-2.0
#pragma once
// Partial observations of a structure for the prediction benchmark, made the way the paper
// makes its training data ("Rendering and point cloud synthesis"): RGB-depth views from
// cameras spread over a viewing sphere at twice the structure's bounding radius, looking at
// its centre; the ground truth is the union of all views' target points, a partial input the
// union of a random 1-8 of them. Here the structure stands on the ground, so the views cover
// the upper hemisphere (elevation 5-65 degrees) and nothing sees it from below.
#include <cmath>
#include <random>
#include <string>
#include <unordered_set>
#include <vector>

#include "flyco/hal/sim/camera_sim.hpp"
#include "flyco/hal/sim/world.hpp"
#include "flyco/perception/segmented_frame_buffer.hpp"

namespace flyco::bench {

struct RenderedView {
  perception::SegmentedFrame frame;
  Eigen::Vector3f position;
  std::vector<Eigen::Vector3f> target_points;  // back-projected target pixels, world
  std::vector<float> depth;                    // m along the optical axis per pixel, 0 = sky
};

// What the onboard map would have seen empty from a set of views: cells of a dense box that a
// view ray crossed before its hit (less a 0.3 m margin), or up to `sky_range` for sky.
class SeenFreeSpace {
 public:
  SeenFreeSpace(const Eigen::Vector3f& centre, float half_size, float cell)
      : lo_(centre - Eigen::Vector3f::Constant(half_size)), cell_(cell), n_(int(std::ceil(2 * half_size / cell))) {
    free_.assign(std::size_t(n_) * n_ * n_, 0);
  }
  void add_view(const RenderedView& v, float sky_range, int pixel_step = 6) {
    const auto& k = v.frame.view.intrinsics;
    const Eigen::Vector3f o = v.position;
    const Eigen::Matrix3f r = v.frame.view.world_from_camera.linear().cast<float>();
    for (int y = 0; y < k.height; y += pixel_step) {
      for (int x = 0; x < k.width; x += pixel_step) {
        const float z = v.depth[std::size_t(y) * k.width + x];
        const Eigen::Vector3f ray = r * Eigen::Vector3f(float((x - k.cx) / k.fx), float((y - k.cy) / k.fy), 1.0F);
        const float length = z > 0 ? z * ray.norm() - 0.3F : sky_range;
        const Eigen::Vector3f d = ray.normalized();
        for (float t = 0; t < length; t += 0.5F * cell_) mark(o + t * d);
      }
    }
  }
  bool is_free(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i c = ((p.cast<float>() - lo_) / cell_).array().floor().cast<int>();
    if ((c.array() < 0).any() || (c.array() >= n_).any()) return false;
    return free_[(std::size_t(c.z()) * n_ + c.y()) * n_ + c.x()] != 0;
  }

 private:
  void mark(const Eigen::Vector3f& p) {
    const Eigen::Vector3i c = ((p - lo_) / cell_).array().floor().cast<int>();
    if ((c.array() < 0).any() || (c.array() >= n_).any()) return;
    free_[(std::size_t(c.z()) * n_ + c.y()) * n_ + c.x()] = 1;
  }
  Eigen::Vector3f lo_;
  float cell_;
  int n_;
  std::vector<std::uint8_t> free_;
};

struct StructureViews {
  Eigen::Vector3f centre;
  float radius = 0;
  std::vector<RenderedView> views;
};

inline perception::CameraView look_at(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const hal::CameraIntrinsics& k) {
  const Eigen::Vector3d f = (to - from).normalized();
  const Eigen::Vector3d right = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = f.cross(right);
  perception::CameraView v;
  v.intrinsics = k;
  v.world_from_camera.linear().col(0) = right;
  v.world_from_camera.linear().col(1) = down;
  v.world_from_camera.linear().col(2) = f;
  v.world_from_camera.translation() = from;
  return v;
}

// `count` views of object `target` (its mesh bounds give centre and radius); every
// `pixel_step`-th pixel of the target back-projected.
inline StructureViews render_views(const hal::sim::World& world, std::uint32_t target, int count, int pixel_step = 2) {
  const auto& mesh = world.object(target)->mesh;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9F), hi = Eigen::Vector3f::Constant(-1e9F);
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3f p(v[0], v[1], v[2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  StructureViews out;
  out.centre = 0.5F * (lo + hi);
  out.radius = 0.5F * (hi - lo).norm();
  hal::sim::CameraSim camera({640, 360, 84.0, 1000.0});
  hal::sim::RenderedImage img;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double elevation = (5.0 + 60.0 * (i + 0.5) / count) * M_PI / 180.0;
    const double azimuth = golden * i;
    const Eigen::Vector3d dir(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    const Eigen::Vector3d from = out.centre.cast<double>() + 2.0 * out.radius * dir;
    RenderedView view;
    view.frame.frame = std::uint64_t(i);
    view.frame.view = look_at(from, out.centre.cast<double>(), camera.intrinsics());
    view.position = from.cast<float>();
    hal::sim::SensorPose pose;
    pose.position = {from.x(), from.y(), from.z()};
    const Eigen::Matrix3d& r = view.frame.view.world_from_camera.linear();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) pose.rotation[std::size_t(3 * a + b)] = r(a, b);
    camera.render(world, pose, {true, true, true}, img);
    const auto& k = img.intrinsics;
    view.frame.image = cv::Mat3b(k.height, k.width);
    view.frame.mask = cv::Mat1b(k.height, k.width);
    std::memcpy(view.frame.image.data, img.bgr.data(), img.bgr.size());
    view.depth = img.depth;
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const std::size_t idx = std::size_t(v) * k.width + u;
        const bool on = img.object_id[idx] == target;
        view.frame.mask(v, u) = on ? 255 : 0;
        if (!on || u % pixel_step != 0 || v % pixel_step != 0) continue;
        const double z = img.depth[idx];
        const Eigen::Vector3d c((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
        view.target_points.push_back((view.frame.view.world_from_camera * c).cast<float>());
      }
    }
    out.views.push_back(std::move(view));
  }
  return out;
}

// Points snapped to `voxel` cells, one per cell (the target map's voxel centres).
inline std::vector<Eigen::Vector3f> voxel_centres(const std::vector<Eigen::Vector3f>& points, float voxel) {
  std::unordered_set<std::uint64_t> seen;
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : points) {
    const Eigen::Vector3i c = (p / voxel).array().floor().cast<int>();
    const std::uint64_t key = (std::uint64_t(c.x() + (1 << 20)) & 0x1FFFFF) | ((std::uint64_t(c.y() + (1 << 20)) & 0x1FFFFF) << 21) |
                              ((std::uint64_t(c.z() + (1 << 20)) & 0x1FFFFF) << 42);
    if (seen.insert(key).second) out.push_back((c.cast<float>() + Eigen::Vector3f::Constant(0.5F)) * voxel);
  }
  return out;
}

}  // namespace flyco::bench
