// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/sim/rsdk_gimbal_sim.hpp"

#include <algorithm>
#include <cmath>

#include "flyco/hal/byte_io.hpp"

namespace flyco::hal::sim {

using namespace dji_rsdk;

void SimRsdkGimbal::step(platform::Nanos now) {
  CanFrame f;
  while (bus_.receive(f, platform::Nanos{0})) {
    if (f.id != kCanIdToGimbal || silent_.load()) continue;
    reassembler_.push({f.data.data(), f.length}, [&](const Frame& frame) { execute(frame, now); });
  }
  move_to(now);
  published_.publish(state_);
}

void SimRsdkGimbal::move_to(platform::Nanos now) {
  if (!started_) {
    started_ = true;
    last_step_ = now;
    return;
  }
  const double dt = double((now - last_step_).count()) / 1e9;
  last_step_ = now;
  if (dt <= 0) return;
  double pitch_rate = 0, yaw_rate = 0;
  if (now < speed_expires_) {
    pitch_rate = state_.pitch_rate_dps;
    yaw_rate = state_.yaw_rate_dps;
  } else {
    state_.pitch_rate_dps = state_.yaw_rate_dps = 0;
    if (moving_) {
      pitch_rate = move_pitch_rate_;
      yaw_rate = move_yaw_rate_;
    }
  }
  auto advance = [&](double& angle, double rate, double target, bool toward_target) {
    rate = std::clamp(rate, -config_.max_rate_dps, config_.max_rate_dps);
    double next = angle + rate * dt;
    if (toward_target && ((rate > 0 && next > target) || (rate < 0 && next < target))) next = target;
    angle = next;
  };
  const bool positional = now >= speed_expires_ && moving_;
  advance(state_.pitch_deg, pitch_rate, target_pitch_, positional);
  advance(state_.yaw_deg, yaw_rate, target_yaw_, positional);
  state_.pitch_deg = std::clamp(state_.pitch_deg, config_.pitch_min_deg, config_.pitch_max_deg);
  state_.yaw_deg = std::clamp(state_.yaw_deg, -180.0, 180.0);
  if (positional && state_.pitch_deg == std::clamp(target_pitch_, config_.pitch_min_deg, config_.pitch_max_deg) &&
      state_.yaw_deg == target_yaw_)
    moving_ = false;
}

void SimRsdkGimbal::reply(const Frame& request, std::span<const std::uint8_t> payload) {
  const std::size_t n = encode_reply(tx_, request.seq, request.cmd_set, request.cmd_id, payload, config_.layout);
  for_each_can_chunk({tx_.data(), n}, [&](std::span<const std::uint8_t> chunk) {
    CanFrame f;
    f.id = kCanIdFromGimbal;
    f.length = static_cast<std::uint8_t>(chunk.size());
    std::copy(chunk.begin(), chunk.end(), f.data.begin());
    (void)bus_.send(f);
  });
}

void SimRsdkGimbal::execute(const Frame& f, platform::Nanos now) {
  move_to(now);  // the command applies from now on
  ++state_.frames;
  std::uint8_t ret[1] = {0x00};
  if (f.is_reply() || f.cmd_set != kCmdSetGimbal) {
    ret[0] = 0x01;
    reply(f, ret);
    return;
  }
  const auto d = f.data;
  switch (f.cmd_id) {
    case cmd::kPositionControl: {
      if (d.size() != 8) {
        ret[0] = 0x01;
        break;
      }
      ++state_.position_commands;
      const double yaw = load_le<std::int16_t>(d.data()) / 10.0;
      const double pitch = load_le<std::int16_t>(d.data() + 4) / 10.0;
      const std::uint8_t ctrl = d[6];
      const double time_s = std::max(0.1, d[7] / 10.0);
      const bool absolute = ctrl & 0x01;
      target_yaw_ = (ctrl & 0x02) ? state_.yaw_deg : (absolute ? yaw : state_.yaw_deg + yaw);
      target_pitch_ = (ctrl & 0x08) ? state_.pitch_deg : (absolute ? pitch : state_.pitch_deg + pitch);
      target_pitch_ = std::clamp(target_pitch_, config_.pitch_min_deg, config_.pitch_max_deg);
      move_pitch_rate_ = (target_pitch_ - state_.pitch_deg) / time_s;
      move_yaw_rate_ = (target_yaw_ - state_.yaw_deg) / time_s;
      moving_ = true;
      speed_expires_ = now;  // position control takes over from speed control
      break;
    }
    case cmd::kSpeedControl: {
      if (d.size() != 7) {
        ret[0] = 0x01;
        break;
      }
      ++state_.speed_commands;
      const bool take = d[6] & 0x80;
      state_.yaw_rate_dps = take ? load_le<std::int16_t>(d.data()) / 10.0 : 0.0;
      state_.pitch_rate_dps = take ? load_le<std::int16_t>(d.data() + 4) / 10.0 : 0.0;
      speed_expires_ = take ? now + config_.speed_command_lifetime : now;
      moving_ = false;
      break;
    }
    case cmd::kGetAngles: {
      ++state_.queries;
      AnglesReply r;
      r.ret = 0;
      r.data_type = 1;
      r.pitch = static_cast<std::int16_t>(std::lround(state_.pitch_deg * 10));
      r.yaw = static_cast<std::int16_t>(std::lround(state_.yaw_deg * 10));
      std::array<std::uint8_t, kAnglesReplySize> payload{};
      encode_angles_reply(payload, r, config_.legacy_order);
      reply(f, payload);
      return;
    }
    default:
      ret[0] = 0x01;  // parse error: command not implemented
      break;
  }
  reply(f, ret);
}

}  // namespace flyco::hal::sim
