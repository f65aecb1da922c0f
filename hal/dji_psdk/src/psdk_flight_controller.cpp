// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/dji_psdk/psdk_flight_controller.hpp"

#include <dji_fc_subscription.h>
#include <dji_flight_controller.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace flyco::hal::dji_psdk {
namespace {

constexpr double kEarthRadius = 6378137.0;  // m, WGS84 equatorial
constexpr double kRadToDeg = 180.0 / M_PI;

platform::Status check(T_DjiReturnCode code, const char* what) {
  if (code == DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS) return platform::Status::ok();
  char buf[160];
  std::snprintf(buf, sizeof buf, "PSDK %s failed: error 0x%08llx", what, static_cast<unsigned long long>(code));
  return platform::Status::error(buf);
}

Quat multiply(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// body FRD -> NED (PSDK) to body FLU -> ENU (FlyCo): q_enu_flu = q_enu_ned * q_ned_frd * q_frd_flu.
Quat frd_ned_to_flu_enu(const Quat& q_ned_frd) {
  const double h = std::sqrt(0.5);
  const Quat q_enu_ned{0, h, h, 0};  // 180 deg about (1, 1, 0): swaps x/y, flips z
  const Quat q_frd_flu{0, 1, 0, 0};  // 180 deg about x
  Quat q = multiply(multiply(q_enu_ned, q_ned_frd), q_frd_flu);
  if (q.w < 0) q = {-q.w, -q.x, -q.y, -q.z};  // same rotation; w >= 0 by convention
  return q;
}

}  // namespace

PsdkFlightController::PsdkFlightController(platform::Clock& clock, PsdkFlightControllerConfig config)
    : clock_(clock), config_(config) {}

platform::Status PsdkFlightController::init() {
  T_DjiFlightControllerRidInfo rid{};  // remote-ID position: filled by the aircraft when zero
  if (auto s = check(DjiFlightController_Init(rid), "DjiFlightController_Init"); !s) return s;
  if (auto s = check(DjiFcSubscription_Init(), "DjiFcSubscription_Init"); !s) return s;
  // Three frequencies (the SDK allows four) and well under 242 bytes per frequency. The M30's
  // attitude and velocity topics go up to 50 Hz.
  struct Topic {
    E_DjiFcSubscriptionTopic topic;
    E_DjiDataSubscriptionTopicFreq freq;
    const char* name;
  };
  const Topic topics[] = {
      {DJI_FC_SUBSCRIPTION_TOPIC_QUATERNION, DJI_DATA_SUBSCRIPTION_TOPIC_50_HZ, "quaternion"},
      {DJI_FC_SUBSCRIPTION_TOPIC_VELOCITY, DJI_DATA_SUBSCRIPTION_TOPIC_50_HZ, "velocity"},
      {DJI_FC_SUBSCRIPTION_TOPIC_POSITION_FUSED, DJI_DATA_SUBSCRIPTION_TOPIC_10_HZ, "fused position"},
      {DJI_FC_SUBSCRIPTION_TOPIC_ALTITUDE_FUSED, DJI_DATA_SUBSCRIPTION_TOPIC_10_HZ, "fused altitude"},
      {DJI_FC_SUBSCRIPTION_TOPIC_BATTERY_INFO, DJI_DATA_SUBSCRIPTION_TOPIC_5_HZ, "battery"},
      {DJI_FC_SUBSCRIPTION_TOPIC_STATUS_FLIGHT, DJI_DATA_SUBSCRIPTION_TOPIC_5_HZ, "flight status"},
  };
  for (const Topic& t : topics) {
    const std::string what = std::string("subscribing to ") + t.name;
    if (auto s = check(DjiFcSubscription_SubscribeTopic(t.topic, t.freq, nullptr), what.c_str()); !s) return s;
  }
  return platform::Status::ok();
}

void PsdkFlightController::deinit() {
  release_authority();
  DjiFcSubscription_DeInit();
  DjiFlightController_DeInit();
}

platform::Status PsdkFlightController::request_authority() {
  if (auto s = check(DjiFlightController_ObtainJoystickCtrlAuthority(),
                     "ObtainJoystickCtrlAuthority (is the remote controller in P-mode?)");
      !s)
    return s;
  T_DjiFlightControllerJoystickMode mode{};
  mode.horizontalControlMode = DJI_FLIGHT_CONTROLLER_HORIZONTAL_VELOCITY_CONTROL_MODE;
  mode.verticalControlMode = DJI_FLIGHT_CONTROLLER_VERTICAL_VELOCITY_CONTROL_MODE;
  mode.yawControlMode = DJI_FLIGHT_CONTROLLER_YAW_ANGLE_RATE_CONTROL_MODE;
  mode.horizontalCoordinate = DJI_FLIGHT_CONTROLLER_HORIZONTAL_GROUND_COORDINATE;
  // Stable mode: a zero command brakes and holds position instead of drifting.
  mode.stableControlMode = DJI_FLIGHT_CONTROLLER_STABLE_CONTROL_MODE_ENABLE;
  DjiFlightController_SetJoystickMode(mode);
  authority_.store(true);
  return platform::Status::ok();
}

void PsdkFlightController::release_authority() {
  if (authority_.exchange(false)) DjiFlightController_ReleaseJoystickCtrlAuthority();
}

platform::Status PsdkFlightController::take_off() {
  if (!authority_.load()) return platform::Status::error("take-off refused: no joystick authority");
  return check(DjiFlightController_StartTakeoff(), "StartTakeoff");
}

platform::Status PsdkFlightController::land() {
  if (!authority_.load()) return platform::Status::error("landing refused: no joystick authority");
  return check(DjiFlightController_StartLanding(), "StartLanding");
}

platform::Status PsdkFlightController::command_velocity(const VelocityCommand& c) {
  if (!c.velocity.finite() || !std::isfinite(c.yaw_rate))
    return platform::Status::error("velocity command with a non-finite value refused");
  if (!authority_.load()) return platform::Status::error("velocity command refused: no joystick authority");
  posted_.publish({c, clock_.now().count(), false});
  return platform::Status::ok();
}

platform::Status PsdkFlightController::brake() {
  if (!authority_.load()) return platform::Status::error("brake refused: no joystick authority");
  posted_.publish({VelocityCommand{}, clock_.now().count(), true});
  return platform::Status::ok();
}

FcTelemetry PsdkFlightController::telemetry() const {
  return telemetry_.latest();
}

PsdkCounters PsdkFlightController::counters() const {
  return published_counters_.latest();
}

void PsdkFlightController::read_telemetry() {
  FcTelemetry t = telemetry();
  T_DjiDataTimestamp stamp{};
  T_DjiFcSubscriptionQuaternion q{};
  T_DjiFcSubscriptionVelocity v{};
  T_DjiFcSubscriptionPositionFused p{};
  T_DjiFcSubscriptionAltitudeFused alt = 0;
  T_DjiFcSubscriptionBatteryInfo battery{};
  T_DjiFcSubscriptionFlightStatus status = 0;
  auto get = [&](E_DjiFcSubscriptionTopic topic, void* out, std::size_t size) {
    const bool ok = DjiFcSubscription_GetLatestValueOfTopic(topic, static_cast<std::uint8_t*>(out),
                                                            static_cast<std::uint32_t>(size), &stamp) ==
                    DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
    if (!ok) ++counters_.telemetry_errors;
    return ok;
  };
  bool valid = true;
  if (get(DJI_FC_SUBSCRIPTION_TOPIC_QUATERNION, &q, sizeof q))
    t.attitude = frd_ned_to_flu_enu({q.q0, q.q1, q.q2, q.q3});
  else
    valid = false;
  if (get(DJI_FC_SUBSCRIPTION_TOPIC_VELOCITY, &v, sizeof v))
    t.velocity = {v.data.y, v.data.x, v.data.z};  // (north, east, up) -> (east, north, up)
  else
    valid = false;
  if (get(DJI_FC_SUBSCRIPTION_TOPIC_POSITION_FUSED, &p, sizeof p) &&
      get(DJI_FC_SUBSCRIPTION_TOPIC_ALTITUDE_FUSED, &alt, sizeof alt) && std::isfinite(p.latitude) &&
      std::isfinite(p.longitude) && p.visibleSatelliteNumber > 0) {
    if (!have_origin_) {
      have_origin_ = true;
      lat0_ = p.latitude;
      lon0_ = p.longitude;
      alt0_ = alt;
    }
    // Equirectangular about the origin: well under a centimetre of error within a kilometre.
    t.position = {(p.longitude - lon0_) * std::cos(lat0_) * kEarthRadius, (p.latitude - lat0_) * kEarthRadius,
                  double(alt) - alt0_};
  } else {
    valid = false;
  }
  if (get(DJI_FC_SUBSCRIPTION_TOPIC_BATTERY_INFO, &battery, sizeof battery)) {
    t.battery_fraction = battery.percentage / 100.0;
    t.battery_voltage = battery.voltage / 1000.0;
  }
  if (get(DJI_FC_SUBSCRIPTION_TOPIC_STATUS_FLIGHT, &status, sizeof status)) {
    t.state = status == 0 ? FlightState::kStopped : status == 1 ? FlightState::kOnGround : FlightState::kInAir;
  }
  t.t_sample = clock_.now();
  t.have_authority = authority_.load();
  t.valid = valid;
  telemetry_.publish(t);
}

void PsdkFlightController::service() {
  if (authority_.load()) {
    PostedCommand posted;
    VelocityCommand c{};
    if (posted_.read(posted) && clock_.now() - platform::Nanos{posted.t_ns} <= config_.command_watchdog) {
      c = posted.command;
      watchdog_active_ = false;
    } else if (!watchdog_active_) {
      watchdog_active_ = true;  // commands stopped (or never came): zero = brake and hover
      ++counters_.watchdog_brakes;
    }
    T_DjiFlightControllerJoystickCommand cmd{};
    const double h = std::hypot(c.velocity.x, c.velocity.y);
    const double k = h > config_.max_horizontal_speed ? config_.max_horizontal_speed / h : 1.0;
    cmd.x = static_cast<float>(c.velocity.y * k);  // north
    cmd.y = static_cast<float>(c.velocity.x * k);  // east
    cmd.z = static_cast<float>(std::clamp(c.velocity.z, -config_.max_vertical_speed, config_.max_vertical_speed));
    // FlyCo's yaw rate is counter-clockwise from above; the ground frame's is clockwise, in deg/s.
    cmd.yaw = static_cast<float>(-std::clamp(c.yaw_rate, -config_.max_yaw_rate, config_.max_yaw_rate) * kRadToDeg);
    if (DjiFlightController_ExecuteJoystickAction(cmd) == DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS) {
      ++counters_.commands_sent;
    } else {
      // The aircraft took authority back (RC switch, low battery, RC lost...): stop sending.
      ++counters_.command_errors;
      authority_.store(false);
    }
  }
  read_telemetry();
  published_counters_.publish(counters_);
}

}  // namespace flyco::hal::dji_psdk
