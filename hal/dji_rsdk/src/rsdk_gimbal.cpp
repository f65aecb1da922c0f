// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/dji_rsdk/rsdk_gimbal.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::hal::dji_rsdk {
namespace {

constexpr double kDeciDegPerRad = 1800.0 / M_PI;

std::int16_t to_decidegrees(double rad) {
  return static_cast<std::int16_t>(std::lround(std::clamp(rad * kDeciDegPerRad, -1800.0, 1800.0)));
}

}  // namespace

RsdkGimbal::RsdkGimbal(platform::Clock& clock, CanBus& bus, RsdkGimbalConfig config)
    : clock_(clock), bus_(bus), config_(config) {}

platform::Status RsdkGimbal::command_angles(double pitch, double yaw, platform::Nanos duration) {
  if (!std::isfinite(pitch) || !std::isfinite(yaw))
    return platform::Status::error("gimbal: non-finite angle command refused");
  if (bus_.error_state() == CanErrorState::kBusOff) return platform::Status::error("gimbal: CAN bus off");
  Setpoint sp;
  sp.kind = Setpoint::Kind::kAngles;
  sp.pitch = std::clamp(pitch, config_.limits.pitch_min, config_.limits.pitch_max);
  sp.yaw = yaw;
  // The move may not be faster than the rate limit allows.
  const GimbalAttitude now = attitude();
  const double travel = std::max(std::abs(sp.pitch - now.pitch), std::abs(sp.yaw - now.yaw));
  const double min_s = travel / config_.limits.max_rate;
  sp.duration_ns = std::max<std::int64_t>(duration.count(), std::llround(min_s * 1e9));
  sp.t_set_ns = clock_.now().count();
  setpoint_.publish(sp);
  return platform::Status::ok();
}

platform::Status RsdkGimbal::command_rates(double pitch_rate, double yaw_rate) {
  if (!std::isfinite(pitch_rate) || !std::isfinite(yaw_rate))
    return platform::Status::error("gimbal: non-finite rate command refused");
  if (bus_.error_state() == CanErrorState::kBusOff) return platform::Status::error("gimbal: CAN bus off");
  Setpoint sp;
  sp.kind = Setpoint::Kind::kRates;
  sp.pitch = std::clamp(pitch_rate, -config_.limits.max_rate, config_.limits.max_rate);
  sp.yaw = std::clamp(yaw_rate, -config_.limits.max_rate, config_.limits.max_rate);
  sp.t_set_ns = clock_.now().count();
  setpoint_.publish(sp);
  return platform::Status::ok();
}

bool RsdkGimbal::send_command(std::uint8_t cmd_id, std::span<const std::uint8_t> payload) {
  const auto seq = seq_bytes(next_seq_++);  // LSB first; replies are matched on the raw bytes
  const std::size_t n = encode_frame(tx_, kCmdTypeRequest, seq, kCmdSetGimbal, cmd_id, payload);
  bool ok = n > 0;
  for_each_can_chunk({tx_.data(), n}, [&](std::span<const std::uint8_t> chunk) {
    CanFrame f;
    f.id = kCanIdToGimbal;
    f.length = static_cast<std::uint8_t>(chunk.size());
    std::copy(chunk.begin(), chunk.end(), f.data.begin());
    if (ok && !bus_.send(f)) ok = false;
  });
  if (ok) {
    ++counters_.commands_sent;
    if (cmd_id == cmd::kGetAngles) {
      pending_query_ = {true, seq, cmd_id, clock_.now() + config_.reply_timeout};
    }
  } else {
    ++counters_.errors;
  }
  return ok;
}

void RsdkGimbal::send_setpoint(const Setpoint& sp, platform::Nanos now) {
  std::array<std::uint8_t, 16> payload{};
  if (sp.kind == Setpoint::Kind::kAngles) {
    PositionCommand c;
    c.pitch = to_decidegrees(sp.pitch);
    c.yaw = to_decidegrees(sp.yaw);
    c.ignore_roll = true;
    c.time_for_action = static_cast<std::uint8_t>(std::clamp<std::int64_t>((sp.duration_ns + 50'000'000) / 100'000'000, 1, 255));
    send_command(cmd::kPositionControl, {payload.data(), encode_position_payload(payload, c)});
  } else if (sp.kind == Setpoint::Kind::kRates) {
    SpeedCommand c;
    c.pitch = to_decidegrees(sp.pitch);
    c.yaw = to_decidegrees(sp.yaw);
    send_command(cmd::kSpeedControl, {payload.data(), encode_speed_payload(payload, c)});
    last_speed_sent_ = now;
  }
}

void RsdkGimbal::send_zero_rate(bool release) {
  std::array<std::uint8_t, 16> payload{};
  SpeedCommand c;
  c.take_control = !release;
  send_command(cmd::kSpeedControl, {payload.data(), encode_speed_payload(payload, c)});
}

void RsdkGimbal::handle(const Frame& f, platform::Nanos now) {
  if (!f.is_reply()) return;
  ++counters_.replies;
  if (pending_query_.active && f.seq == pending_query_.seq) {
    pending_query_.active = false;
    const auto payload = parse_reply(f, kCmdSetGimbal, cmd::kGetAngles, kAnglesReplySize);
    AnglesReply r;
    if (payload.empty() || !decode_angles_reply(payload, config_.legacy_angle_order, r) || r.ret != 0) {
      ++counters_.errors;
      return;
    }
    if (r.data_type == 0) return;  // gimbal not ready yet
    GimbalAttitude a;
    a.t_sample = now;
    a.pitch = r.pitch / kDeciDegPerRad;
    a.yaw = r.yaw / kDeciDegPerRad;
    a.roll = r.roll / kDeciDegPerRad;
    a.valid = true;
    attitude_.publish(a);
    return;
  }
  // Replies to position and speed commands carry only a return code.
  const auto pos = parse_reply(f, kCmdSetGimbal, cmd::kPositionControl, 1);
  const auto spd = parse_reply(f, kCmdSetGimbal, cmd::kSpeedControl, 1);
  const auto code = !pos.empty() ? pos : spd;
  if (code.empty() || code[0] != 0) ++counters_.errors;
}

bool RsdkGimbal::service(platform::Nanos timeout) {
  const platform::Nanos start = clock_.now();
  if (bus_.error_state() == CanErrorState::kBusOff) {
    if (!bus_off_reported_) {
      FLYCO_LOG_ERROR("gimbal", "CAN bus off: gimbal unavailable until the bus recovers");
      bus_off_reported_ = true;
    }
    // Keep reading: the controller's restart arrives as an error frame, and anything else
    // received while bus-off is stale.
    CanFrame stale;
    while (bus_.receive(stale, timeout) && bus_.error_state() == CanErrorState::kBusOff) {
    }
    reassembler_.reset();
    published_counters_.publish(counters_);
    return bus_.error_state() != CanErrorState::kBusOff;
  }
  bus_off_reported_ = false;

  // New setpoint from the control thread.
  Setpoint sp;
  std::uint64_t version = 0;
  if (setpoint_.read(sp, version) && version != setpoint_version_) {
    setpoint_version_ = version;
    active_ = sp;
    send_setpoint(sp, start);
  }
  if (active_.kind == Setpoint::Kind::kRates) {
    if (start - platform::Nanos{active_.t_set_ns} > config_.rate_command_lifetime) {
      // The caller stopped renewing it: stop the gimbal rather than let it drift on.
      FLYCO_LOG_WARN("gimbal", "rate command not renewed for %.1f s: stopping the gimbal",
                     double(config_.rate_command_lifetime.count()) / 1e9);
      send_zero_rate(true);
      active_.kind = Setpoint::Kind::kNone;
    } else if (start - last_speed_sent_ >= config_.speed_keepalive) {
      send_setpoint(active_, start);
    }
  }
  if (pending_query_.active && start > pending_query_.deadline) {
    pending_query_.active = false;
    ++counters_.timeouts;
  }
  if (!pending_query_.active && start >= next_poll_) {
    const std::uint8_t attitude_kind[1] = {0x01};
    send_command(cmd::kGetAngles, attitude_kind);
    next_poll_ = start + config_.attitude_poll_period;
  }

  // Take what has arrived, waiting up to `timeout` for more (0: just what is pending, as the
  // lockstep simulation calls it).
  const platform::Nanos until = start + timeout;
  CanFrame frame;
  for (;;) {
    const platform::Nanos left = std::max(platform::Nanos{0}, until - clock_.now());
    if (!bus_.receive(frame, left)) break;
    if (frame.id != kCanIdFromGimbal || frame.extended) continue;
    reassembler_.push({frame.data.data(), frame.length}, [&](const Frame& f) { handle(f, clock_.now()); });
  }
  const std::uint64_t bad = reassembler_.stats().bad_frames;
  counters_.errors += bad - bad_frames_counted_;
  bad_frames_counted_ = bad;
  published_counters_.publish(counters_);
  return true;
}

GimbalAttitude RsdkGimbal::attitude() const {
  return attitude_.latest();
}

GimbalCounters RsdkGimbal::counters() const {
  return published_counters_.latest();
}

}  // namespace flyco::hal::dji_rsdk
