// SPDX-License-Identifier: Apache-2.0
#pragma once
// The paper's perception ablation in simulation ("Ablation: perception"): a flight around a
// target that touches a similar-looking neighbour, the simulated foundation model set to leak,
// drift and then collapse, and two perception pipelines fed the same frames: plain projection
// of the mask onto the points (vanilla keyframes), and cross-modal refinement. Shared by the
// scenario test and the refinement benchmark.
//
// The scene: a 12 x 8 x 7 m brick-red building with a 6 x 6 x 5 m annex of the same colour
// built against its east wall, a pole, and the ground. The drone circles at 22 m and 6 m up,
// 0.8 degrees per frame at 10 Hz, the gimbal on the building, except for 25 frames when the
// gimbal looks away (the target leaves the view, as when the drone turns to avoid something).
// LiDAR: random rays over the Mid-360's field of view from the drone, each return with the
// object it hit as ground truth.
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "flyco/hal/sim/camera_sim.hpp"
#include "flyco/hal/sim/world.hpp"
#include "flyco/perception/camera_view.hpp"
#include "flyco/perception/sim_segmenter.hpp"

namespace flyco::scenario {

inline hal::sim::TriangleMesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, hal::sim::Rgb colour) {
  hal::sim::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back({(i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z()});
  const std::uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                      {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.colours.push_back(colour);
  }
  return m;
}

struct AblationWorld {
  hal::sim::World world;
  std::uint32_t ground = 0, target = 0, annex = 0, pole = 0;
};

inline platform::Status build_ablation_world(AblationWorld& w) {
  const hal::sim::Rgb brick{150, 62, 45};
  w.ground = w.world.add_ground(150);
  w.target = w.world.add_mesh("building", hal::sim::ObjectRole::kTarget, box_mesh({-6, -4, 0}, {6, 4, 7}, brick));
  w.annex = w.world.add_mesh("annex", hal::sim::ObjectRole::kClutter, box_mesh({6, -3, 0}, {12, 3, 5}, brick));
  w.pole = w.world.add_mesh("pole", hal::sim::ObjectRole::kClutter, box_mesh({-14.5F, 8.5F, 0}, {-13.5F, 9.5F, 8}, {90, 90, 90}));
  return w.world.commit();
}

struct AblationFrame {
  Eigen::Vector3d drone;
  perception::CameraView view;
  std::vector<Eigen::Vector3f> points;        // world
  std::vector<std::uint32_t> point_objects;   // ground truth per point
};

class AblationFlight {
 public:
  static constexpr int kFrames = 300;
  static constexpr int kLookAwayBegin = 120, kLookAwayEnd = 145;

  // The test flies 320 x 180 frames with 1,500 rays each (few return: from 6 m up the Mid-360's
  // -7 degree lower edge meets the ground beyond its range); the benchmark the full 640 x 360
  // camera and the 20,000 rays the Mid-360 casts in 100 ms.
  AblationFlight(const AblationWorld& w, int rays_per_frame = 1500, int width = 320, int height = 180)
      : w_(w), camera_({.width = width, .height = height, .horizontal_fov_deg = 84.0, .max_range = 200.0}), rays_(rays_per_frame) {}

  // LiDAR returns only, at frame k's pose, until at least `count` points were collected.
  void scan_points(int k, std::size_t count, AblationFrame& out) {
    hal::sim::RenderedImage image;
    frame(k, out, image);
    AblationFrame more = out;
    while (out.points.size() < count) {
      scan(more, 20'000);
      out.points.insert(out.points.end(), more.points.begin(), more.points.end());
      out.point_objects.insert(out.point_objects.end(), more.point_objects.begin(), more.point_objects.end());
    }
  }

  // Frame k's pose, image, object ids and LiDAR points.
  void frame(int k, AblationFrame& out, hal::sim::RenderedImage& image) {
    const double a = (-90.0 + 0.8 * k) * M_PI / 180.0;  // start south of the building
    out.drone = Eigen::Vector3d(2 + 22 * std::cos(a), 22 * std::sin(a), 6);
    Eigen::Vector3d look = Eigen::Vector3d(0, 0, 3.5) - out.drone;
    if (k >= kLookAwayBegin && k < kLookAwayEnd) look = Eigen::AngleAxisd(100 * M_PI / 180, Eigen::Vector3d::UnitZ()) * look;
    const Eigen::Vector3d z = look.normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d r;
    r.col(0) = x;
    r.col(1) = y;
    r.col(2) = z;
    hal::sim::SensorPose pose;
    pose.position = {out.drone.x(), out.drone.y(), out.drone.z()};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) pose.rotation[std::size_t(3 * i + j)] = r(i, j);
    camera_.render(w_.world, pose, {.colour = true, .object_ids = true, .depth = false}, image);
    out.view.intrinsics = camera_.intrinsics();
    out.view.world_from_camera = Eigen::Isometry3d::Identity();
    out.view.world_from_camera.linear() = r;
    out.view.world_from_camera.translation() = out.drone;
    scan(out, k == 0 ? rays_ * 6 : rays_);
  }

  static cv::Mat_<std::uint16_t> ids_of(hal::sim::RenderedImage& image) {
    return cv::Mat_<std::uint16_t>(image.intrinsics.height, image.intrinsics.width, image.object_id.data());
  }
  static cv::Mat3b bgr_of(hal::sim::RenderedImage& image) {
    return cv::Mat3b(image.intrinsics.height, image.intrinsics.width, reinterpret_cast<cv::Vec3b*>(image.bgr.data()));
  }

 private:
  // Random directions over the Mid-360's field of view (360 x [-7, 52] degrees).
  void scan(AblationFrame& out, int n) {
    std::uniform_real_distribution<double> azimuth(-M_PI, M_PI), sin_elevation(std::sin(-7 * M_PI / 180), std::sin(52 * M_PI / 180));
    std::normal_distribution<float> noise(0.0F, 0.02F);
    std::vector<hal::sim::Ray> rays(static_cast<std::size_t>(n));
    for (auto& ray : rays) {
      const double az = azimuth(rng_), se = sin_elevation(rng_), ce = std::sqrt(1 - se * se);
      ray.origin = {float(out.drone.x()), float(out.drone.y()), float(out.drone.z())};
      ray.direction = {float(ce * std::cos(az)), float(ce * std::sin(az)), float(se)};
      ray.t_max = 40.0F;
    }
    std::vector<hal::sim::RayHit> hits(rays.size());
    w_.world.cast(rays, hits);
    out.points.clear();
    out.point_objects.clear();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (hits[i].object_id == 0) continue;
      const float d = hits[i].distance + noise(rng_);
      out.points.emplace_back(rays[i].origin[0] + d * rays[i].direction[0], rays[i].origin[1] + d * rays[i].direction[1],
                              rays[i].origin[2] + d * rays[i].direction[2]);
      out.point_objects.push_back(hits[i].object_id);
    }
  }

  const AblationWorld& w_;
  hal::sim::CameraSim camera_;
  int rays_;
  std::mt19937 rng_{7};
};

// The failure settings of the ablation: leak into the annex, drift, collapse on stale memory.
inline perception::SimSegmenterConfig ablation_model(const AblationWorld& w) {
  perception::SimSegmenterConfig c;
  c.seed = 20;
  c.ignore_ids = {0, std::uint16_t(w.ground)};
  c.look_alike_ids = {std::uint16_t(w.annex)};
  c.leak_per_frame = 0.02;
  c.drift_px_per_frame = 0.3;
  c.collapse_view_change_deg = 35;
  return c;
}

}  // namespace flyco::scenario
