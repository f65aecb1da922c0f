// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/sim/lidar_sim.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::hal::sim {
namespace {

// R2 sequence constants: 1/g and 1/g^2 for the plastic number g (x^3 = x + 1).
constexpr double kPlastic = 1.32471795724474602596;
constexpr double kA1 = 1.0 / kPlastic;
constexpr double kA2 = 1.0 / (kPlastic * kPlastic);

std::array<double, 3> rotate(const std::array<double, 9>& r, double x, double y, double z) {
  return {r[0] * x + r[1] * y + r[2] * z, r[3] * x + r[4] * y + r[5] * z, r[6] * x + r[7] * y + r[8] * z};
}

}  // namespace

LidarSim::LidarSim(LidarSimConfig config)
    : config_(config), rng_(config.seed), noise_(0.0, config.range_noise_sigma) {
  rays_.resize(LidarPacket::kMaxPoints);
  hits_.resize(LidarPacket::kMaxPoints);
  points_.resize(LidarPacket::kMaxPoints);
  dirs_.resize(LidarPacket::kMaxPoints);
}

void LidarSim::measure(const World& world, const SensorPose& a, const SensorPose& b, double frac0,
                       double frac1, std::size_t n) {
  const double el_min = config_.elevation_min_deg * M_PI / 180.0;
  const double el_span = (config_.elevation_max_deg - config_.elevation_min_deg) * M_PI / 180.0;
  auto& dirs_sensor = dirs_;
  for (std::size_t i = 0; i < n; ++i) {
    const double k = double(index_ + i);
    const double u = std::fmod(0.5 + kA1 * k, 1.0);
    const double v = std::fmod(0.5 + kA2 * k, 1.0);
    const double az = 2 * M_PI * u;
    const double el = el_min + el_span * v;
    dirs_sensor[i] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    // The sensor moves during the packet: place each ray's origin at its own time.
    const double f = n > 1 ? frac0 + (frac1 - frac0) * double(i) / double(n - 1) : frac0;
    const Vec3 o{a.position.x + (b.position.x - a.position.x) * f, a.position.y + (b.position.y - a.position.y) * f,
                 a.position.z + (b.position.z - a.position.z) * f};
    const auto d = rotate(a.rotation, dirs_sensor[i][0], dirs_sensor[i][1], dirs_sensor[i][2]);
    rays_[i].origin = {float(o.x), float(o.y), float(o.z)};
    rays_[i].direction = {float(d[0]), float(d[1]), float(d[2])};
    rays_[i].t_max = float(config_.range_max);
  }
  world.cast(std::span<const Ray>(rays_.data(), n), std::span<RayHit>(hits_.data(), n));
  rays_cast_ += n;
  const double interval = point_interval_ns();
  for (std::size_t i = 0; i < n; ++i) {
    LidarPoint& p = points_[i];
    p = LidarPoint{};
    p.t_offset_ns = static_cast<std::uint32_t>(std::llround(interval * double(i)));
    const RayHit& h = hits_[i];
    if (h.object_id == 0 || h.distance < config_.range_min) continue;  // no return: zero point
    const double r = std::max(config_.range_min, double(h.distance) + noise_(rng_));
    p.x = float(dirs_sensor[i][0] * r);
    p.y = float(dirs_sensor[i][1] * r);
    p.z = float(dirs_sensor[i][2] * r);
    const auto& d = rays_[i].direction;
    const double cos_inc = std::abs(d[0] * h.normal[0] + d[1] * h.normal[1] + d[2] * h.normal[2]);
    p.reflectivity = static_cast<std::uint8_t>(std::clamp(40.0 + 160.0 * cos_inc, 0.0, 255.0));
  }
  index_ += n;
}

}  // namespace flyco::hal::sim
