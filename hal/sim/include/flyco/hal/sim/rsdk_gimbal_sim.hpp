// SPDX-License-Identifier: Apache-2.0
#pragma once
// A simulated DJI R SDK gimbal on the far end of a CAN bus: it reassembles the host's frames,
// executes position control (absolute, over the commanded time), speed control (which expires
// 0.5 s after the last speed command, as on the real gimbal) and attitude queries, and answers
// in either reply layout. Its mechanics are a rate-limited two-axis joint.
#include <array>

#include <atomic>

#include "flyco/hal/can_bus.hpp"
#include "flyco/hal/dji_rsdk/protocol.hpp"
#include "flyco/platform/clock.hpp"
#include "flyco/platform/latest_value.hpp"

namespace flyco::hal::sim {

struct SimGimbalConfig {
  dji_rsdk::ReplyLayout layout = dji_rsdk::ReplyLayout::kWithCmdPrefix;
  dji_rsdk::LegacyAngleOrder legacy_order = dji_rsdk::LegacyAngleOrder::kYawRollPitch;
  double pitch_min_deg = -100.0, pitch_max_deg = 45.0;  // mechanical stops
  double max_rate_dps = 120.0;                          // motor limit
  platform::Nanos speed_command_lifetime = std::chrono::milliseconds(500);
};

struct SimGimbalState {
  double pitch_deg = 0, yaw_deg = 0;
  double pitch_rate_dps = 0, yaw_rate_dps = 0;  // current speed-control rates
  std::uint64_t frames = 0;
  std::uint64_t speed_commands = 0;
  std::uint64_t position_commands = 0;
  std::uint64_t queries = 0;
};

class SimRsdkGimbal {
 public:
  SimRsdkGimbal(CanBus& bus, SimGimbalConfig config) : bus_(bus), config_(config) {}

  // Handles every frame waiting on the bus and moves the joints to simulated time `now`. One
  // thread (the simulator's) calls it.
  void step(platform::Nanos now);
  // Any thread: the state as of the last step.
  SimGimbalState state() const { return published_.latest(); }
  // Any thread: stop answering (a gimbal that has lost power or its CAN link).
  void set_silent(bool silent) { silent_.store(silent); }

 private:
  void execute(const dji_rsdk::Frame& f, platform::Nanos now);
  void reply(const dji_rsdk::Frame& request, std::span<const std::uint8_t> payload);
  void move_to(platform::Nanos now);

  CanBus& bus_;
  SimGimbalConfig config_;
  SimGimbalState state_;
  platform::LatestValue<SimGimbalState> published_;
  dji_rsdk::Reassembler reassembler_;
  std::atomic<bool> silent_{false};
  bool started_ = false;
  platform::Nanos last_step_{0};
  platform::Nanos speed_expires_{0};
  // Position control in progress.
  bool moving_ = false;
  double target_pitch_ = 0, target_yaw_ = 0;
  double move_pitch_rate_ = 0, move_yaw_rate_ = 0;
  std::array<std::uint8_t, dji_rsdk::kMaxFrame> tx_{};
};

}  // namespace flyco::hal::sim
