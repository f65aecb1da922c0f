// SPDX-License-Identifier: Apache-2.0
// Scene files are TOML, read with toml++ (header-only; this and platform/src/param_file.cpp are
// the only translation units that include it).
#include "flyco/hal/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <toml++/toml.h>

namespace flyco::hal::sim {
namespace {

namespace fs = std::filesystem;

// Collects errors with file:line:column, so one pass reports everything that is wrong.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  std::string where(const toml::node& n) const {
    return file_ + ":" + std::to_string(n.source().begin.line) + ":" + std::to_string(n.source().begin.column) + ": ";
  }
  void error(const toml::node& n, const std::string& key, const std::string& what) {
    errors_ += where(n) + key + ": " + what + "\n";
  }
  void error(const std::string& what) { errors_ += file_ + ": " + what + "\n"; }

  // Refuses keys outside `allowed`.
  void only(const toml::table& t, const std::string& table_name, std::initializer_list<const char*> allowed) {
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& [k, v] : t)
      if (!ok.count(std::string(k.str()))) error(v, table_name + "." + std::string(k.str()), "unknown key");
  }

  double number(const toml::table& t, const std::string& table_name, const char* key, double def, double lo, double hi) {
    const toml::node* n = t.get(key);
    if (n == nullptr) return def;
    double v = 0;
    if (auto d = n->as_floating_point()) {
      v = d->get();
    } else if (auto i = n->as_integer()) {
      v = double(i->get());
    } else {
      error(*n, table_name + "." + key, "expected a number");
      return def;
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      error(*n, table_name + "." + key, "value " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
                                            std::to_string(hi) + "]");
      return def;
    }
    return v;
  }

  std::string text(const toml::table& t, const std::string& table_name, const char* key, bool required) {
    const toml::node* n = t.get(key);
    if (n == nullptr) {
      if (required) error(table_name + "." + key + ": missing");
      return {};
    }
    if (auto s = n->as_string()) return s->get();
    error(*n, table_name + "." + key, "expected a string");
    return {};
  }

  template <std::size_t N>
  std::optional<std::array<double, N>> numbers(const toml::table& t, const std::string& table_name, const char* key) {
    const toml::node* n = t.get(key);
    if (n == nullptr) return std::nullopt;
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != N) {
      error(*n, table_name + "." + key, "expected an array of " + std::to_string(N) + " numbers");
      return std::nullopt;
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      const toml::node& e = *a->get(i);
      if (auto d = e.as_floating_point()) {
        out[i] = d->get();
      } else if (auto k = e.as_integer()) {
        out[i] = double(k->get());
      } else {
        error(e, table_name + "." + key, "expected numbers");
        return std::nullopt;
      }
      if (!std::isfinite(out[i])) {
        error(e, table_name + "." + key, "non-finite value");
        return std::nullopt;
      }
    }
    return out;
  }

  const toml::table* table(const toml::table& root, const char* key) {
    const toml::node* n = root.get(key);
    if (n == nullptr) return nullptr;
    if (auto t = n->as_table()) return t;
    error(*n, key, "expected a table");
    return nullptr;
  }

  const std::string& errors() const { return errors_; }

 private:
  std::string file_;
  std::string errors_;
};

}  // namespace

platform::Status load_scene(const std::string& path, Scene& out) {
  toml::parse_result parsed = toml::parse_file(path);
  if (!parsed) {
    const auto& e = parsed.error();
    return platform::Status::error(path + ":" + std::to_string(e.source().begin.line) + ":" +
                                   std::to_string(e.source().begin.column) + ": syntax error: " +
                                   std::string(e.description()));
  }
  const toml::table& root = parsed.table();
  Reader r(path);
  Scene s;
  r.only(root, "", {"scene", "object", "prompt", "takeoff", "lidar", "camera", "vehicle"});
  const fs::path dir = fs::path(path).parent_path();

  if (const toml::table* t = r.table(root, "scene")) {
    r.only(*t, "scene", {"name", "seed", "ground_half_size"});
    s.name = r.text(*t, "scene", "name", true);
    s.seed = static_cast<std::uint64_t>(r.number(*t, "scene", "seed", 1, 0, 9.0e15));
    s.ground_half_size = r.number(*t, "scene", "ground_half_size", 200, 1, 100000);
  } else {
    r.error("missing [scene] table");
  }

  int targets = 0;
  if (const toml::node* objs = root.get("object")) {
    const toml::array* a = objs->as_array();
    if (a == nullptr) r.error(*objs, "object", "expected [[object]] tables");
    for (std::size_t i = 0; a != nullptr && i < a->size(); ++i) {
      const toml::table* t = a->get(i)->as_table();
      if (t == nullptr) {
        r.error(*a->get(i), "object", "expected a table");
        continue;
      }
      const std::string name = "object[" + std::to_string(i) + "]";
      r.only(*t, name, {"name", "mesh", "role", "position", "yaw_deg", "scale", "colour", "outer_mesh"});
      SceneObject o;
      o.name = r.text(*t, name, "name", true);
      const std::string mesh = r.text(*t, name, "mesh", true);
      o.mesh_path = (dir / mesh).string();
      if (!mesh.empty() && !fs::exists(o.mesh_path)) r.error(*t->get("mesh"), name + ".mesh", "no such file " + o.mesh_path);
      if (t->contains("outer_mesh")) {
        const std::string outer = r.text(*t, name, "outer_mesh", false);
        o.outer_mesh_path = (dir / outer).string();
        if (!fs::exists(o.outer_mesh_path)) r.error(*t->get("outer_mesh"), name + ".outer_mesh", "no such file " + o.outer_mesh_path);
      }
      const std::string role = r.text(*t, name, "role", true);
      if (role == "target") {
        o.role = ObjectRole::kTarget;
        ++targets;
      } else if (role == "clutter") {
        o.role = ObjectRole::kClutter;
      } else if (!role.empty()) {
        r.error(*t->get("role"), name + ".role", "expected \"target\" or \"clutter\", got \"" + role + "\"");
      }
      if (auto p = r.numbers<3>(*t, name, "position")) o.placement.position = {(*p)[0], (*p)[1], (*p)[2]};
      o.placement.yaw = r.number(*t, name, "yaw_deg", 0, -360, 360) * M_PI / 180.0;
      o.placement.scale = r.number(*t, name, "scale", 1, 1e-3, 1e3);
      if (auto c = r.numbers<3>(*t, name, "colour")) {
        Rgb rgb{};
        for (int k = 0; k < 3; ++k) rgb[k] = static_cast<std::uint8_t>(std::clamp((*c)[k], 0.0, 255.0));
        o.colour = rgb;
      }
      s.objects.push_back(std::move(o));
    }
  }
  if (targets != 1) r.error("exactly one object must have role = \"target\" (found " + std::to_string(targets) + ")");

  if (const toml::table* t = r.table(root, "camera")) {
    r.only(*t, "camera", {"width", "height", "hfov_deg", "max_range"});
    s.camera.width = int(r.number(*t, "camera", "width", s.camera.width, 16, 8192));
    s.camera.height = int(r.number(*t, "camera", "height", s.camera.height, 16, 8192));
    s.camera.horizontal_fov_deg = r.number(*t, "camera", "hfov_deg", s.camera.horizontal_fov_deg, 5, 170);
    s.camera.max_range = r.number(*t, "camera", "max_range", s.camera.max_range, 1, 10000);
  }
  if (const toml::table* t = r.table(root, "prompt")) {
    r.only(*t, "prompt", {"text", "box", "clicks"});
    s.prompt.text = r.text(*t, "prompt", "text", true);
    if (auto b = r.numbers<4>(*t, "prompt", "box")) {
      const std::array<int, 4> box{int((*b)[0]), int((*b)[1]), int((*b)[2]), int((*b)[3])};
      if (box[0] < 0 || box[1] < 0 || box[2] >= s.camera.width || box[3] >= s.camera.height || box[0] >= box[2] ||
          box[1] >= box[3])
        r.error(*t->get("box"), "prompt.box", "box must satisfy 0 <= x0 < x1 < width and 0 <= y0 < y1 < height");
      else
        s.prompt.box = box;
    }
    if (const toml::node* c = t->get("clicks")) {
      const toml::array* a = c->as_array();
      for (std::size_t i = 0; a != nullptr && i < a->size(); ++i) {
        const toml::array* uv = a->get(i)->as_array();
        if (uv == nullptr || uv->size() != 2 || !uv->get(0)->is_number() || !uv->get(1)->is_number()) {
          r.error(*a->get(i), "prompt.clicks", "expected [u, v] pairs");
          continue;
        }
        s.prompt.clicks.push_back({int(uv->get(0)->value_or(0.0)), int(uv->get(1)->value_or(0.0))});
      }
    }
    if (!s.prompt.box && s.prompt.clicks.empty()) r.error("prompt: give a box or at least one click");
  } else {
    r.error("missing [prompt] table");
  }
  if (const toml::table* t = r.table(root, "takeoff")) {
    r.only(*t, "takeoff", {"position", "yaw_deg"});
    if (auto p = r.numbers<3>(*t, "takeoff", "position")) s.takeoff_position = {(*p)[0], (*p)[1], (*p)[2]};
    s.takeoff_yaw = r.number(*t, "takeoff", "yaw_deg", 0, -360, 360) * M_PI / 180.0;
  }
  if (const toml::table* t = r.table(root, "lidar")) {
    r.only(*t, "lidar", {"points_per_second", "range_min", "range_max", "range_noise_sigma", "mount"});
    const std::string mount = r.text(*t, "lidar", "mount", false);
    if (!mount.empty() && !lidar_mount_from_name(mount, s.lidar_mount)) {
      r.error(*t->get("mount"), "lidar.mount", "expected \"upright\" or \"inverted\", got \"" + mount + "\"");
    }
    s.lidar.points_per_second = r.number(*t, "lidar", "points_per_second", s.lidar.points_per_second, 1000, 2e6);
    s.lidar.range_min = r.number(*t, "lidar", "range_min", s.lidar.range_min, 0, 10);
    s.lidar.range_max = r.number(*t, "lidar", "range_max", s.lidar.range_max, 1, 500);
    s.lidar.range_noise_sigma = r.number(*t, "lidar", "range_noise_sigma", s.lidar.range_noise_sigma, 0, 1);
  }
  if (const toml::table* t = r.table(root, "vehicle")) {
    r.only(*t, "vehicle", {"gust_sigma", "endurance_s", "radius"});
    s.vehicle.gust_sigma = r.number(*t, "vehicle", "gust_sigma", 0, 0, 20);
    s.vehicle.endurance_s = r.number(*t, "vehicle", "endurance_s", s.vehicle.endurance_s, 10, 36000);
    s.vehicle.radius = r.number(*t, "vehicle", "radius", s.vehicle.radius, 0.05, 5);
  }
  s.lidar.seed = s.seed;
  s.vehicle.seed = s.seed + 1;
  if (!r.errors().empty()) {
    std::string e = r.errors();
    e.pop_back();
    return platform::Status::error(e);
  }
  out = std::move(s);
  return platform::Status::ok();
}

platform::Status build_world(const Scene& scene, World& world, std::uint32_t& target_id) {
  world.add_ground(scene.ground_half_size);
  for (const SceneObject& o : scene.objects) {
    std::uint32_t id = 0;
    const Rgb* colour = o.colour ? &*o.colour : nullptr;
    if (auto s = world.load_mesh(o.mesh_path, o.name, o.role, o.placement, id, colour); !s) return s;
    if (o.role == ObjectRole::kTarget) target_id = id;
  }
  return world.commit();
}

}  // namespace flyco::hal::sim
