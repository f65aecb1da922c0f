// SPDX-License-Identifier: Apache-2.0
#pragma once
// A structure for the global planner's tests and benchmarks: the closed surface it plans on
// (tests/data/closed/, see SOURCE.txt there) and the true mesh the simulator's coverage
// evaluator scores against, plus the conversions between the planner's 5-DoF viewpoints and the
// simulator's camera pose and intrinsics.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "flyco/hal/sim/coverage_evaluator.hpp"
#include "flyco/hal/sim/world.hpp"
#include "flyco/planning/camera_model.hpp"
#include "flyco/planning/surface_mesh.hpp"
#include "flyco/planning/triangle_bvh.hpp"

namespace flyco::test {

// Loads a mesh file into a SurfaceMesh, moved by `shift`.
inline platform::Status load_surface(const std::string& path, planning::SurfaceMesh& out,
                                     const Eigen::Vector3f& shift = Eigen::Vector3f::Zero()) {
  hal::sim::World world;
  std::uint32_t id = 0;
  auto status = world.load_mesh(path, "surface", hal::sim::ObjectRole::kTarget, {}, id);
  if (!status.is_ok()) return status;
  const auto& m = world.object(id)->mesh;
  out.vertices.clear();
  for (const auto& v : m.vertices) out.vertices.emplace_back(Eigen::Vector3f(v[0], v[1], v[2]) + shift);
  out.triangles = m.triangles;
  return platform::Status::ok();
}

inline hal::sim::TriangleMesh to_world_mesh(const planning::SurfaceMesh& m) {
  hal::sim::TriangleMesh out;
  for (const auto& v : m.vertices) out.vertices.push_back({v.x(), v.y(), v.z()});
  out.triangles = m.triangles;
  out.colours.assign(m.triangles.size(), {200, 200, 200});
  return out;
}

// The optical frame (x right, y down, z forward) of a viewpoint, as the simulator takes it.
inline hal::sim::SensorPose camera_pose(const planning::Viewpoint& vp) {
  const Eigen::Vector3f f = planning::view_direction(vp.pitch, vp.yaw);
  const Eigen::Vector3f right(std::sin(vp.yaw), -std::cos(vp.yaw), 0.0F);
  const Eigen::Vector3f down = -right.cross(f);
  hal::sim::SensorPose pose;
  pose.position = {vp.position.x(), vp.position.y(), vp.position.z()};
  for (int r = 0; r < 3; ++r) {
    pose.rotation[std::size_t(r * 3 + 0)] = right[r];
    pose.rotation[std::size_t(r * 3 + 1)] = down[r];
    pose.rotation[std::size_t(r * 3 + 2)] = f[r];
  }
  return pose;
}

// A pinhole camera with the planner's fields of view.
inline hal::CameraIntrinsics intrinsics_for(const planning::CameraModel& camera, int width = 960) {
  hal::CameraIntrinsics k;
  k.width = width;
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * camera.hfov);
  k.height = int(std::lround(2.0 * k.fy * std::tan(0.5 * camera.vfov)));
  k.cx = 0.5 * (k.width - 1);
  k.cy = 0.5 * (k.height - 1);
  return k;
}

// A world holding `truth` (the structure as the simulator sees it) and an evaluator over the
// part of it within `skin` metres of the closed surface: the outside a camera can reach, not
// the floors and walls inside the shell, nor the horizontal faces it stands on (below 0.3 m).
struct CoverageScene {
  hal::sim::World world;
  std::uint32_t target = 0;
  std::unique_ptr<hal::sim::CoverageEvaluator> evaluator;
  double full_area = 0;  // m^2 of the true mesh before the restriction
};

inline platform::Status make_coverage_scene(const hal::sim::TriangleMesh& truth, const planning::SurfaceMesh& closed,
                                            float skin, const planning::CameraModel& camera, double grid,
                                            CoverageScene& scene) {
  scene.target = scene.world.add_mesh("target", hal::sim::ObjectRole::kTarget, truth);
  auto status = scene.world.commit();
  if (!status.is_ok()) return status;
  hal::sim::CoverageConfig config;
  config.grid = grid;
  config.max_range = camera.max_range;
  config.max_incidence_deg = camera.max_incidence * 180.0 / M_PI;
  scene.evaluator = std::make_unique<hal::sim::CoverageEvaluator>(scene.world, scene.target, config);
  scene.full_area = scene.evaluator->surface_area();
  planning::TriangleBvh shell;
  shell.build(closed);
  scene.evaluator->restrict_to([&](const hal::sim::SurfaceSample& s) {
    if (s.position[2] < 0.3F && std::abs(s.normal[2]) > 0.5F) return false;
    return shell.any_within(Eigen::Vector3f(s.position[0], s.position[1], s.position[2]), skin);
  });
  return platform::Status::ok();
}

inline double fly_viewpoints(CoverageScene& scene, const std::vector<planning::Viewpoint>& viewpoints,
                             const planning::CameraModel& camera) {
  const hal::CameraIntrinsics k = intrinsics_for(camera);
  for (const auto& vp : viewpoints) scene.evaluator->observe(camera_pose(vp), k);
  return scene.evaluator->completeness();
}

}  // namespace flyco::test
