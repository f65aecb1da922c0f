// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated Mid-360's optics: a non-repetitive scan pattern over 360 deg x (-7 deg to
// +52 deg) at 200,000 points/s, ray-cast into the World, with range limits and Gaussian range
// noise. Points come out in packets of 96 in the sensor frame, as the real sensor sends them;
// a ray with no return gives a zero point, as the real one does.
//
// Pattern: the two angles follow the R2 low-discrepancy sequence (additive recurrence with the
// plastic number), so coverage builds up uniformly and never repeats, like the Mid-360's rosette.
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "flyco/hal/lidar.hpp"
#include "flyco/hal/sim/world.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::hal::sim {

struct LidarSimConfig {
  double points_per_second = 200'000;
  double elevation_min_deg = -7.0;
  double elevation_max_deg = 52.0;
  double range_min = 0.1;   // m
  double range_max = 40.0;  // m
  double range_noise_sigma = 0.02;  // m
  std::uint64_t seed = 1;
};

// Sensor pose in the world: position and rotation (row-major 3x3, sensor -> world).
struct SensorPose {
  Vec3 position;
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

class LidarSim {
 public:
  explicit LidarSim(LidarSimConfig config);

  // Measures from `from` to `to` (simulated time) while the sensor moves linearly from pose a to
  // pose b, and calls emit(std::span<const LidarPoint> points, std::uint64_t t_first_ns,
  // std::uint64_t span_ns) once per full packet. Sensor time is simulated time here.
  template <class Emit>
  void scan(const World& world, const SensorPose& a, const SensorPose& b, platform::Nanos from,
            platform::Nanos to, Emit&& emit);

  std::uint64_t rays_cast() const { return rays_cast_; }

 private:
  void measure(const World& world, const SensorPose& a, const SensorPose& b, double frac0,
               double frac1, std::size_t n);
  double point_interval_ns() const { return 1e9 / config_.points_per_second; }

  LidarSimConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
  std::uint64_t index_ = 0;        // next point of the pattern
  double carry_ns_ = 0;            // time owed to the next point
  std::uint64_t rays_cast_ = 0;
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
  std::vector<LidarPoint> points_;  // one packet
  std::vector<std::array<double, 3>> dirs_;  // its ray directions, sensor frame
};

template <class Emit>
void LidarSim::scan(const World& world, const SensorPose& a, const SensorPose& b, platform::Nanos from,
                    platform::Nanos to, Emit&& emit) {
  const double interval = point_interval_ns();
  const double span = double((to - from).count());
  // Whole packets only: points accumulate across calls until 96 are due.
  double t = carry_ns_;
  while (t + interval * double(LidarPacket::kMaxPoints - 1) < span) {
    const double t0 = t;
    measure(world, a, b, t0 / span, (t0 + interval * double(LidarPacket::kMaxPoints - 1)) / span,
            LidarPacket::kMaxPoints);
    emit(std::span<const LidarPoint>(points_), static_cast<std::uint64_t>(from.count() + std::llround(t0)),
         static_cast<std::uint64_t>(std::llround(interval * double(LidarPacket::kMaxPoints - 1))));
    t += interval * double(LidarPacket::kMaxPoints);
  }
  carry_ns_ = t - span;
}

}  // namespace flyco::hal::sim
