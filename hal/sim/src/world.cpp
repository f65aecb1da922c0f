// SPDX-License-Identifier: Apache-2.0
// The only translation unit that includes Embree and Assimp.
#include "flyco/hal/sim/world.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <embree3/rtcore.h>

#include <assimp/Importer.hpp>
#include <algorithm>
#include <cmath>
#include <limits>

namespace flyco::hal::sim {

const char* to_string(ObjectRole r) {
  switch (r) {
    case ObjectRole::kGround: return "ground";
    case ObjectRole::kTarget: return "target";
    case ObjectRole::kClutter: return "clutter";
  }
  return "?";
}

struct World::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Embree() {
    // One build thread keeps runs repeatable and leaves the second core to the stack.
    device = rtcNewDevice("threads=1");
    scene = rtcNewScene(device);
  }
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

World::World() : embree_(std::make_unique<Embree>()) {}
World::~World() = default;

platform::Status World::load_mesh(const std::string& path, const std::string& name, ObjectRole role,
                                  const Placement& placement, std::uint32_t& id_out, const Rgb* override_colour) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                aiProcess_FindDegenerates | aiProcess_DropNormals);
  if (scene == nullptr) return platform::Status::error(path + ": cannot load mesh: " + importer.GetErrorString());
  TriangleMesh mesh;
  const double c = std::cos(placement.yaw), s = std::sin(placement.yaw);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    Rgb colour{180, 180, 180};
    if (in->mMaterialIndex < scene->mNumMaterials) {
      aiColor3D kd(0.7F, 0.7F, 0.7F);
      scene->mMaterials[in->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, kd);
      colour = {static_cast<std::uint8_t>(std::clamp(kd.r, 0.0F, 1.0F) * 255),
                static_cast<std::uint8_t>(std::clamp(kd.g, 0.0F, 1.0F) * 255),
                static_cast<std::uint8_t>(std::clamp(kd.b, 0.0F, 1.0F) * 255)};
    }
    if (override_colour != nullptr) colour = *override_colour;
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const aiVector3D& p = in->mVertices[v];
      const double x = p.x * placement.scale, y = p.y * placement.scale, z = p.z * placement.scale;
      mesh.vertices.push_back({static_cast<float>(c * x - s * y + placement.position.x),
                               static_cast<float>(s * x + c * y + placement.position.y),
                               static_cast<float>(z + placement.position.z)});
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the importer
      mesh.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      mesh.colours.push_back(colour);
    }
  }
  if (mesh.triangles.empty()) return platform::Status::error(path + ": no triangles in mesh");
  for (const auto& v : mesh.vertices)
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
      return platform::Status::error(path + ": non-finite vertex coordinates");
  id_out = add_mesh(name, role, std::move(mesh));
  return platform::Status::ok();
}

std::uint32_t World::add_mesh(const std::string& name, ObjectRole role, TriangleMesh mesh) {
  RTCGeometry geom = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.vertices[i][k];
  auto* t = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) t[3 * i + k] = mesh.triangles[i][k];
  rtcCommitGeometry(geom);
  const unsigned geom_id = rtcAttachGeometry(embree_->scene, geom);
  rtcReleaseGeometry(geom);
  WorldObject obj;
  obj.name = name;
  obj.id = geom_id + 1;
  obj.role = role;
  obj.mesh = std::move(mesh);
  objects_.push_back(std::move(obj));
  committed_ = false;
  return geom_id + 1;
}

std::uint32_t World::add_ground(double half_size, Rgb colour) {
  TriangleMesh m;
  const auto h = static_cast<float>(half_size);
  m.vertices = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.colours = {colour, colour};
  return add_mesh("ground", ObjectRole::kGround, std::move(m));
}

platform::Status World::commit() {
  rtcCommitScene(embree_->scene);
  if (rtcGetDeviceError(embree_->device) != RTC_ERROR_NONE)
    return platform::Status::error("world: Embree failed to build the scene");
  committed_ = true;
  return platform::Status::ok();
}

const WorldObject* World::object(std::uint32_t id) const {
  if (id == 0 || id > objects_.size()) return nullptr;
  return &objects_[id - 1];
}

namespace {

void fill(RTCRayHit& rh, const Ray& r) {
  rh.ray.org_x = r.origin[0];
  rh.ray.org_y = r.origin[1];
  rh.ray.org_z = r.origin[2];
  rh.ray.dir_x = r.direction[0];
  rh.ray.dir_y = r.direction[1];
  rh.ray.dir_z = r.direction[2];
  rh.ray.tnear = 0.0F;
  rh.ray.tfar = r.t_max;
  rh.ray.mask = 0xFFFFFFFF;
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

RayHit to_hit(const RTCRayHit& rh) {
  RayHit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.distance = rh.ray.tfar;
  h.object_id = rh.hit.geomID + 1;
  h.triangle = rh.hit.primID;
  const float n = std::sqrt(rh.hit.Ng_x * rh.hit.Ng_x + rh.hit.Ng_y * rh.hit.Ng_y + rh.hit.Ng_z * rh.hit.Ng_z);
  if (n > 0) h.normal = {rh.hit.Ng_x / n, rh.hit.Ng_y / n, rh.hit.Ng_z / n};
  return h;
}

}  // namespace

RayHit World::cast(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  fill(rh, ray);
  rtcIntersect1(embree_->scene, &context, &rh);
  return to_hit(rh);
}

void World::cast(std::span<const Ray> rays, std::span<RayHit> hits) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  // Packets of 16 rays: Embree traverses them together, which pays off for the coherent rays
  // of a camera and costs nothing for a LiDAR's.
  constexpr std::size_t kPacket = 16;
  const std::size_t n = std::min(rays.size(), hits.size());
  std::size_t i = 0;
  for (; i + kPacket <= n; i += kPacket) {
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[kPacket];
    for (std::size_t k = 0; k < kPacket; ++k) {
      const Ray& r = rays[i + k];
      valid[k] = -1;
      rh.ray.org_x[k] = r.origin[0];
      rh.ray.org_y[k] = r.origin[1];
      rh.ray.org_z[k] = r.origin[2];
      rh.ray.dir_x[k] = r.direction[0];
      rh.ray.dir_y[k] = r.direction[1];
      rh.ray.dir_z[k] = r.direction[2];
      rh.ray.tnear[k] = 0.0F;
      rh.ray.tfar[k] = r.t_max;
      rh.ray.mask[k] = 0xFFFFFFFF;
      rh.ray.flags[k] = 0;
      rh.ray.time[k] = 0;
      rh.ray.id[k] = static_cast<unsigned>(k);
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, embree_->scene, &context, &rh);
    for (std::size_t k = 0; k < kPacket; ++k) {
      RayHit& h = hits[i + k];
      if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
        h = RayHit{};
        continue;
      }
      h.distance = rh.ray.tfar[k];
      h.object_id = rh.hit.geomID[k] + 1;
      h.triangle = rh.hit.primID[k];
      const float nx = rh.hit.Ng_x[k], ny = rh.hit.Ng_y[k], nz = rh.hit.Ng_z[k];
      const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
      h.normal = len > 0 ? std::array<float, 3>{nx / len, ny / len, nz / len} : std::array<float, 3>{};
    }
  }
  for (; i < n; ++i) hits[i] = cast(rays[i]);
}

namespace {

struct Closest {
  const std::vector<WorldObject>* objects = nullptr;
  double best = 0;
  bool include_ground = false;
  std::uint32_t best_id = 0;
};

// Closest point on triangle abc to p, by the region tests of Ericson, Real-Time Collision
// Detection, section 5.1.5; returns the squared distance.
double squared_distance_to_triangle(const std::array<double, 3>& p, const std::array<float, 3>& fa,
                                    const std::array<float, 3>& fb, const std::array<float, 3>& fc) {
  auto sub = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
    return std::array<double, 3>{x[0] - y[0], x[1] - y[1], x[2] - y[2]};
  };
  auto dot = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  };
  const std::array<double, 3> a{fa[0], fa[1], fa[2]}, b{fb[0], fb[1], fb[2]}, c{fc[0], fc[1], fc[2]};
  const auto ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  auto at = [&](double u, double v) {  // point a + u ab + v ac
    const std::array<double, 3> q{a[0] + u * ab[0] + v * ac[0], a[1] + u * ab[1] + v * ac[1],
                                  a[2] + u * ab[2] + v * ac[2]};
    const auto d = sub(p, q);
    return dot(d, d);
  };
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return dot(ap, ap);
  const auto bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return dot(bp, bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return at(d1 / (d1 - d3), 0);
  const auto cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return dot(cp, cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return at(0, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(1 - w, w);  // on edge bc
  }
  const double denom = 1.0 / (va + vb + vc);
  return at(vb * denom, vc * denom);
}

bool closest_query(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<Closest*>(args->userPtr);
  const WorldObject& obj = (*state->objects)[args->geomID];
  if (obj.role == ObjectRole::kGround && !state->include_ground) return false;
  const auto& t = obj.mesh.triangles[args->primID];
  const std::array<double, 3> p{args->query->x, args->query->y, args->query->z};
  const double d2 = squared_distance_to_triangle(p, obj.mesh.vertices[t[0]], obj.mesh.vertices[t[1]],
                                                 obj.mesh.vertices[t[2]]);
  const double d = std::sqrt(d2);
  if (d < args->query->radius) {
    args->query->radius = static_cast<float>(d);
    state->best = d;
    state->best_id = obj.id;
    return true;  // the search radius shrank
  }
  return false;
}

}  // namespace

double World::clearance(const Vec3& p, double max_distance, bool include_ground,
                        std::uint32_t* nearest_id) const {
  RTCPointQuery q;
  q.x = static_cast<float>(p.x);
  q.y = static_cast<float>(p.y);
  q.z = static_cast<float>(p.z);
  q.radius = static_cast<float>(max_distance);
  q.time = 0;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  Closest state{&objects_, max_distance, include_ground, 0};
  rtcPointQuery(embree_->scene, &q, &context, closest_query, &state);
  if (nearest_id != nullptr) *nearest_id = state.best_id;
  return state.best;
}

}  // namespace flyco::hal::sim
