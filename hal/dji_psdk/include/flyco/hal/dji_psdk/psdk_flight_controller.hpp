// SPDX-License-Identifier: Apache-2.0
#pragma once
// FlightController on DJI's Payload SDK (PSDK 3.x, M30-class aircraft via the E-Port): joystick
// authority, take-off and landing, velocity + yaw-rate commands in the ground frame, and
// telemetry from the subscription API, converted to FlyCo's frames (world ENU with the origin at
// the first position fix, body FLU).
//
// All joystick traffic goes out from the FC link thread's service() at its rate: the control
// thread only posts the latest command. PSDK documents no command timeout, so service() applies
// its own watchdog and sends a zero command (which, with stable mode on, brakes and hovers) when
// the control thread's commands stop.
//
// Built only with -DFLYCO_WITH_DJI_PSDK=ON and FLYCO_DJI_PSDK_DIR; CI compiles it against a fake
// of just the functions it calls (tests/fakes/dji_psdk).
#include <atomic>

#include "flyco/hal/flight_controller.hpp"
#include "flyco/platform/latest_value.hpp"

namespace flyco::hal::dji_psdk {

struct PsdkFlightControllerConfig {
  platform::Nanos command_watchdog = std::chrono::milliseconds(500);
  double max_horizontal_speed = 5.0;  // m/s (the SDK allows 30)
  double max_vertical_speed = 2.0;    // m/s (the SDK allows 5)
  double max_yaw_rate = 60.0 * 3.14159265358979323846 / 180.0;  // rad/s (the SDK allows 150 deg/s)
};

struct PsdkCounters {
  std::uint64_t commands_sent = 0;
  std::uint64_t command_errors = 0;
  std::uint64_t watchdog_brakes = 0;
  std::uint64_t telemetry_errors = 0;
};

struct PostedCommand {
  VelocityCommand command;
  std::int64_t t_ns = 0;
  bool brake = false;
};

class PsdkFlightController final : public FlightController {
 public:
  PsdkFlightController(platform::Clock& clock, PsdkFlightControllerConfig config = {});

  // Boot thread, after DjiCore_Init: flight-controller and subscription modules, topics.
  platform::Status init();
  void deinit();

  platform::Status request_authority() override;
  void release_authority() override;
  platform::Status take_off() override;
  platform::Status land() override;
  platform::Status command_velocity(const VelocityCommand& command) override;
  platform::Status brake() override;
  FcTelemetry telemetry() const override;

  // FC link thread, 50 Hz: reads telemetry, sends the latest command (or the watchdog's zero).
  void service();
  PsdkCounters counters() const;

 private:
  void read_telemetry();

  platform::Clock& clock_;
  PsdkFlightControllerConfig config_;
  std::atomic<bool> authority_{false};
  platform::LatestValue<PostedCommand> posted_;
  platform::LatestValue<FcTelemetry> telemetry_;
  platform::LatestValue<PsdkCounters> published_counters_;
  // FC link thread state.
  PsdkCounters counters_;
  bool have_origin_ = false;
  double lat0_ = 0, lon0_ = 0, alt0_ = 0;
  bool watchdog_active_ = false;
};

}  // namespace flyco::hal::dji_psdk
