// SPDX-License-Identifier: Apache-2.0
#include "scene_seed.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace flyco::sim_app {
namespace {

constexpr double kTakeoffRadius = 3.0;     // m
constexpr double kTakeoffClearance = 2.0;  // m, from any object at 1 m height
constexpr double kHeadingDeg = 15.0;

// Independent streams from one seed, so that adding a draw to one part does not move the rest.
std::uint64_t stream(std::uint64_t seed, std::uint64_t part) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (part + 1);  // splitmix64
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

hal::sim::Scene seeded_scene(const hal::sim::Scene& scene, const hal::sim::World& world, std::uint64_t seed) {
  hal::sim::Scene s = scene;
  if (seed == 0) return s;
  std::mt19937_64 rng(stream(seed, 0));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const double r = kTakeoffRadius * std::sqrt(unit(rng)), a = 2 * M_PI * unit(rng);
    const hal::Vec3 p{scene.takeoff_position.x + r * std::cos(a), scene.takeoff_position.y + r * std::sin(a), scene.takeoff_position.z};
    if (world.clearance({p.x, p.y, p.z + 1.0}, kTakeoffClearance + 1.0) < kTakeoffClearance) continue;
    s.takeoff_position = p;
    break;
  }
  s.takeoff_yaw = scene.takeoff_yaw + (2 * unit(rng) - 1) * kHeadingDeg * M_PI / 180.0;
  s.seed = stream(seed, 1);
  s.lidar.seed = stream(seed, 2);
  s.vehicle.seed = stream(seed, 3);
  return s;
}

std::optional<std::array<int, 4>> seeded_box(const hal::sim::RenderedImage& frame, std::uint32_t target, std::uint64_t seed) {
  const int w = frame.intrinsics.width, h = frame.intrinsics.height;
  int x0 = w, y0 = h, x1 = -1, y1 = -1;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (frame.object_id[std::size_t(v) * std::size_t(w) + std::size_t(u)] == target) {
        x0 = std::min(x0, u);
        x1 = std::max(x1, u);
        y0 = std::min(y0, v);
        y1 = std::max(y1, v);
      }
  if (x1 < 0) return std::nullopt;
  std::mt19937_64 rng(stream(seed, 4));
  std::uniform_real_distribution<double> loose(0.05, 0.25);
  const double bw = x1 - x0 + 1, bh = y1 - y0 + 1;
  return std::array<int, 4>{std::max(0, int(x0 - loose(rng) * bw)), std::max(0, int(y0 - loose(rng) * bh)),
                            std::min(w - 1, int(x1 + loose(rng) * bw)), std::min(h - 1, int(y1 + loose(rng) * bh))};
}

}  // namespace flyco::sim_app
