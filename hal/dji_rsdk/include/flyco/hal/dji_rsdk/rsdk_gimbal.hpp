// SPDX-License-Identifier: Apache-2.0
#pragma once
// Gimbal driver for DJI R SDK gimbals over CAN. The control thread sets angle or rate
// setpoints (latest wins, lock-free); the gimbal driver thread turns them into R SDK frames,
// resends rate commands so they do not expire on the gimbal (a speed command is effective for
// 0.5 s only), stops a rate command its caller has stopped renewing, and polls the attitude.
#include <array>
#include <atomic>

#include "flyco/hal/can_bus.hpp"
#include "flyco/hal/dji_rsdk/protocol.hpp"
#include "flyco/hal/gimbal.hpp"
#include "flyco/platform/latest_value.hpp"
#include "flyco/platform/log.hpp"

namespace flyco::hal::dji_rsdk {

struct RsdkGimbalConfig {
  GimbalLimits limits;
  platform::Nanos attitude_poll_period = std::chrono::milliseconds(100);
  platform::Nanos reply_timeout = std::chrono::milliseconds(100);
  // Rate commands are resent this often (the gimbal drops one after 0.5 s).
  platform::Nanos speed_keepalive = std::chrono::milliseconds(100);
  // A rate command that its caller has not renewed for this long is stopped.
  platform::Nanos rate_command_lifetime = std::chrono::milliseconds(1000);
  LegacyAngleOrder legacy_angle_order = LegacyAngleOrder::kYawRollPitch;
};

// What the control thread last asked for (outside the class: LatestValue needs a complete type).
struct GimbalSetpoint {
  enum class Kind : std::uint8_t { kNone, kAngles, kRates } kind = Kind::kNone;
  double pitch = 0, yaw = 0;  // rad or rad/s
  std::int64_t duration_ns = 0;
  std::int64_t t_set_ns = 0;  // clock time the caller set it
};

class RsdkGimbal final : public Gimbal {
 public:
  RsdkGimbal(platform::Clock& clock, CanBus& bus, RsdkGimbalConfig config);

  platform::Status command_angles(double pitch, double yaw, platform::Nanos duration) override;
  platform::Status command_rates(double pitch_rate, double yaw_rate) override;
  bool service(platform::Nanos timeout) override;
  GimbalAttitude attitude() const override;
  GimbalLimits limits() const override { return config_.limits; }
  GimbalCounters counters() const override;

 private:
  using Setpoint = GimbalSetpoint;
  struct Pending {
    bool active = false;
    std::array<std::uint8_t, 2> seq{};
    std::uint8_t cmd_id = 0;
    platform::Nanos deadline{0};
  };

  bool send_command(std::uint8_t cmd_id, std::span<const std::uint8_t> payload);
  void send_setpoint(const Setpoint& sp, platform::Nanos now);
  void send_zero_rate(bool release);
  void handle(const Frame& f, platform::Nanos now);

  platform::Clock& clock_;
  CanBus& bus_;
  RsdkGimbalConfig config_;

  platform::LatestValue<Setpoint> setpoint_;       // control thread -> driver thread
  platform::LatestValue<GimbalAttitude> attitude_;  // driver thread -> anyone
  platform::LatestValue<GimbalCounters> published_counters_;

  // Driver thread state.
  std::uint64_t setpoint_version_ = 0;
  Setpoint active_;
  platform::Nanos last_speed_sent_{0};
  platform::Nanos next_poll_{0};
  Pending pending_query_;
  std::uint16_t next_seq_ = 1;
  Reassembler reassembler_;
  GimbalCounters counters_;
  std::uint64_t bad_frames_counted_ = 0;
  bool bus_off_reported_ = false;
  std::array<std::uint8_t, kMaxFrame> tx_{};
};

}  // namespace flyco::hal::dji_rsdk
