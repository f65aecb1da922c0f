// SPDX-License-Identifier: Apache-2.0
#pragma once
// A two-axis (pitch, yaw) camera gimbal. Angles in radians in code; pitch down is negative.
#include <cstdint>

#include "flyco/platform/clock.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::hal {

struct GimbalLimits {
  double pitch_min = -100.0 * 3.14159265358979323846 / 180.0;  // rad (−100°)
  double pitch_max = 45.0 * 3.14159265358979323846 / 180.0;    // rad (+45°)
  double max_rate = 20.0 * 3.14159265358979323846 / 180.0;     // rad/s per axis
};

struct GimbalAttitude {
  platform::Nanos t_sample{0};
  double pitch = 0, yaw = 0, roll = 0;  // rad; yaw relative to the aircraft's nose
  bool valid = false;
};

struct GimbalCounters {
  std::uint64_t commands_sent = 0;
  std::uint64_t replies = 0;
  std::uint64_t errors = 0;       // error replies, checksum failures, malformed frames
  std::uint64_t timeouts = 0;     // queries without an answer in time
};

class Gimbal {
 public:
  virtual ~Gimbal() = default;

  // Control thread. Commands are non-blocking: they are queued or sent at once and return
  // within a CAN frame's time. Values outside the limits are clamped (rates) or refused
  // (non-finite values return an error and send nothing).
  virtual platform::Status command_angles(double pitch, double yaw, platform::Nanos duration) = 0;
  virtual platform::Status command_rates(double pitch_rate, double yaw_rate) = 0;

  // Gimbal driver thread: exchanges frames with the device (keep-alive of rate commands,
  // attitude polling), waiting up to `timeout`. False once the device is unusable.
  virtual bool service(platform::Nanos timeout) = 0;

  // Any thread, lock-free: the latest attitude feedback.
  virtual GimbalAttitude attitude() const = 0;
  virtual GimbalLimits limits() const = 0;
  virtual GimbalCounters counters() const = 0;
};

}  // namespace flyco::hal
