// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated world: static triangle meshes (loaded from OBJ, PLY, STL or OFF with Assimp),
// each an object with an id and a role, ray-cast and distance-queried with Embree. Every
// simulated sensor and the collision check ask this one structure.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "flyco/hal/geometry.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::hal::sim {

enum class ObjectRole : std::uint8_t { kGround, kTarget, kClutter };
const char* to_string(ObjectRole r);

using Rgb = std::array<std::uint8_t, 3>;

struct TriangleMesh {
  std::vector<std::array<float, 3>> vertices;       // m, world frame (ENU)
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Rgb> colours;                          // one per triangle (material diffuse colour)
};

// Where a mesh file goes: scaled about its origin, turned by yaw about +z, then moved.
struct Placement {
  Vec3 position;
  double yaw = 0;  // rad
  double scale = 1;
};

struct WorldObject {
  std::string name;
  std::uint32_t id = 0;  // 1.. ; 0 means "nothing" in hits and id images
  ObjectRole role = ObjectRole::kClutter;
  TriangleMesh mesh;
};

struct Ray {
  std::array<float, 3> origin{};
  std::array<float, 3> direction{};  // unit length
  float t_max = 1e30F;
};

struct RayHit {
  float distance = 0;        // m; meaningful when object_id != 0
  std::uint32_t object_id = 0;
  std::uint32_t triangle = 0;
  std::array<float, 3> normal{};  // unit geometric normal (not oriented)
};

class World {
 public:
  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Loads every mesh in the file as one object; `colour` (optional) replaces the materials'
  // colours. Errors name the file and what was wrong.
  platform::Status load_mesh(const std::string& path, const std::string& name, ObjectRole role,
                             const Placement& placement, std::uint32_t& id_out,
                             const Rgb* colour = nullptr);
  std::uint32_t add_mesh(const std::string& name, ObjectRole role, TriangleMesh mesh);
  // A square ground plane at z = 0, centred on the origin.
  std::uint32_t add_ground(double half_size, Rgb colour = {110, 130, 95});

  // Builds the acceleration structure; call after adding objects, before any query.
  platform::Status commit();

  // Thread-safe after commit().
  RayHit cast(const Ray& ray) const;
  void cast(std::span<const Ray> rays, std::span<RayHit> hits) const;
  // Distance from `p` to the nearest surface, or `max_distance` if none is nearer; the ground
  // object is left out unless asked for. `nearest_id` (optional) gets that surface's object.
  double clearance(const Vec3& p, double max_distance, bool include_ground = false,
                   std::uint32_t* nearest_id = nullptr) const;

  const std::vector<WorldObject>& objects() const { return objects_; }
  const WorldObject* object(std::uint32_t id) const;

 private:
  struct Embree;
  std::unique_ptr<Embree> embree_;
  std::vector<WorldObject> objects_;
  bool committed_ = false;
};

}  // namespace flyco::hal::sim
