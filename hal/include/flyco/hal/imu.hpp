// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <cstdint>

#include "flyco/hal/geometry.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::hal {

struct ImuSample {
  platform::Nanos t_sample{0};       // stack clock
  std::uint64_t sensor_time_ns = 0;  // sensor's own stamp
  Vec3 gyro;                         // rad/s, sensor frame
  Vec3 accel;                        // m/s^2, sensor frame (converted from g by the driver)
};

// An IMU. On FlyCo it is the Mid-360's built-in one, so the Livox driver implements both Lidar
// and Imu and services both from the same driver thread.
class Imu {
 public:
  virtual ~Imu() = default;
  // Consumer thread (one): next sample, or false. Never blocks, O(1).
  virtual bool read_imu(ImuSample& out) = 0;
};

}  // namespace flyco::hal
