// SPDX-License-Identifier: Apache-2.0
#pragma once
// A simulation scene file (TOML): the meshes with pose and scale, which one is the target, the
// user's prompt (text plus a box or clicks on the first camera frame), the take-off pose, sensor
// settings and the seed. See hal/sim/scenes/default/scene.toml. Unknown keys, wrong types,
// missing meshes and impossible values are refused with file, line and key.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "flyco/hal/sim/camera_sim.hpp"
#include "flyco/hal/sim/lidar_sim.hpp"
#include "flyco/hal/sim/vehicle_sim.hpp"
#include "flyco/hal/sim/world.hpp"

namespace flyco::hal::sim {

struct SceneObject {
  std::string name;
  std::string mesh_path;  // resolved against the scene file's folder
  // Optional: the object's outside as a closed surface (e.g. an alpha wrap from
  // tests/data/closed), same frame as `mesh`. For a target whose mesh has interior faces
  // (floors, the inner side of walls), the completeness measure counts this surface instead;
  // it is also the upper bound's "true mesh". Not part of the world.
  std::string outer_mesh_path;
  ObjectRole role = ObjectRole::kClutter;
  Placement placement;
  std::optional<Rgb> colour;
};

struct ScenePrompt {
  std::string text;
  std::optional<std::array<int, 4>> box;  // x0, y0, x1, y1 in px on the first camera frame
  std::vector<std::array<int, 2>> clicks;  // u, v in px
};

struct Scene {
  std::string name;
  std::uint64_t seed = 1;
  double ground_half_size = 200;
  std::vector<SceneObject> objects;
  ScenePrompt prompt;
  Vec3 takeoff_position;
  double takeoff_yaw = 0;  // rad
  LidarSimConfig lidar;
  LidarMount lidar_mount = LidarMount::kUpright;  // [lidar] mount = "upright" | "inverted"
  CameraSimConfig camera;
  VehicleConfig vehicle;
};

platform::Status load_scene(const std::string& path, Scene& out);

// Loads every mesh into `world` and commits it; `target_id` gets the target's object id.
platform::Status build_world(const Scene& scene, World& world, std::uint32_t& target_id);

}  // namespace flyco::hal::sim
