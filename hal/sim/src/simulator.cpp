// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/sim/simulator.hpp"

#include <cmath>

namespace flyco::hal::sim {
namespace {

std::array<double, 9> yaw_rotation(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

Vec3 body_to_world(const VehicleState& v, const Vec3& offset) {
  const double c = std::cos(v.yaw), s = std::sin(v.yaw);
  return {v.position.x + c * offset.x - s * offset.y, v.position.y + s * offset.x + c * offset.y,
          v.position.z + offset.z};
}

}  // namespace

Simulator::Simulator(const World& world, SimulatorConfig config, platform::Clock& clock)
    : world_(world),
      config_(config),
      vehicle_(config.vehicle, config.start, config.start_yaw),
      lidar_(config.lidar),
      livox_(config.livox),
      can_(socketcan::SocketpairCanBus::make_pair()),
      gimbal_(*can_.second, config.gimbal),
      camera_(config.camera),
      fc_(clock) {}

platform::Status Simulator::open() {
  if (auto s = can_.first->open(); !s) return s;
  if (auto s = livox_.open(); !s) return s;
  fc_.publish(vehicle_.state(), now_);
  return platform::Status::ok();
}

SensorPose Simulator::lidar_pose() const {
  const VehicleState& v = vehicle_.state();
  // world <- body (yaw) <- sensor (the mount: a diagonal rotation, so it scales columns).
  std::array<double, 9> r = yaw_rotation(v.yaw);
  const std::array<double, 3> mount = sensor_to_body_diagonal(config_.lidar_mount);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) r[std::size_t(3 * row + col)] *= mount[std::size_t(col)];
  return {body_to_world(v, config_.lidar_offset), r};
}

SensorPose Simulator::camera_pose() const {
  const VehicleState& v = vehicle_.state();
  // Optical frame (x right, y down, z forward) for gimbal yaw psi (relative to the nose) and
  // pitch theta (down negative): forward = (cos th cos a, cos th sin a, sin th) with a = yaw+psi.
  const double a = v.yaw + gimbal_.state().yaw_deg * M_PI / 180.0;
  const double th = gimbal_.state().pitch_deg * M_PI / 180.0;
  const std::array<double, 3> fwd{std::cos(th) * std::cos(a), std::cos(th) * std::sin(a), std::sin(th)};
  const std::array<double, 3> right{std::sin(a), -std::cos(a), 0.0};
  // down = fwd x right
  const std::array<double, 3> down{fwd[1] * right[2] - fwd[2] * right[1], fwd[2] * right[0] - fwd[0] * right[2],
                                   fwd[0] * right[1] - fwd[1] * right[0]};
  // Columns are the optical axes expressed in the world.
  return {body_to_world(v, config_.camera_offset),
          {right[0], down[0], fwd[0], right[1], down[1], fwd[1], right[2], down[2], fwd[2]}};
}

void Simulator::step_to(platform::Nanos t) {
  while (now_ < t) {
    const platform::Nanos next = std::min(t, now_ + config_.physics_step);
    const SensorPose before = lidar_pose();
    fc_.apply(vehicle_, now_);
    vehicle_.step(double((next - now_).count()) / 1e9, &world_);
    ++stats_.physics_steps;
    const SensorPose after = lidar_pose();
    const bool sampling = livox_.sampling() && !lidar_silent_;
    lidar_.scan(world_, before, after, now_, next,
                [&](std::span<const LidarPoint> pts, std::uint64_t t_first, std::uint64_t span) {
                  if (sampling && livox_.send_points(pts, t_first, span)) ++stats_.lidar_packets;
                });
    while (next_imu_ < next) {
      // The Mid-360's IMU, level with the body (the small tilt of a multirotor is ignored):
      // specific force = acceleration + gravity, rotated into the body frame, in g.
      const VehicleState& v = vehicle_.state();
      const double c = std::cos(v.yaw), s = std::sin(v.yaw);
      constexpr double kG = 9.80665;
      livox::ImuRecord imu;
      // The IMU sits in the sensor, so the mount turns its axes too.
      const std::array<double, 3> mount = sensor_to_body_diagonal(config_.lidar_mount);
      imu.gyro[2] = static_cast<float>(mount[2] * v.yaw_rate);
      imu.accel[0] = static_cast<float>(mount[0] * (c * v.acceleration.x + s * v.acceleration.y) / kG);
      imu.accel[1] = static_cast<float>(mount[1] * (-s * v.acceleration.x + c * v.acceleration.y) / kG);
      imu.accel[2] = static_cast<float>(mount[2] * (v.acceleration.z + kG) / kG);
      if (sampling && livox_.send_imu(imu, static_cast<std::uint64_t>(next_imu_.count()))) ++stats_.imu_packets;
      next_imu_ += config_.imu_period;
    }
    now_ = next;
    gimbal_.step(now_);
    livox_.service_commands();
    fc_.publish(vehicle_.state(), now_);
  }
}

void Simulator::send_malformed_lidar_burst(int count) {
  for (int i = 0; i < count; ++i) {
    std::array<std::uint8_t, 40> junk{};
    for (std::size_t k = 0; k < junk.size(); ++k) junk[k] = static_cast<std::uint8_t>(i * 31 + int(k) * 7);
    livox_.send_garbage(junk);
  }
}

}  // namespace flyco::hal::sim
