// SPDX-License-Identifier: Apache-2.0
#pragma once
// State of the fake PSDK that tests set up and inspect. Behaviour follows the documented SDK:
// authority only with the remote controller in P-mode, joystick actions only with authority,
// at most four subscription frequencies and 242 bytes of topics per frequency, no topic
// subscribed twice.
#include <map>
#include <string>
#include <vector>

#include "dji_fc_subscription.h"
#include "dji_flight_controller.h"

namespace flyco::fake_psdk {

struct State {
  bool rc_in_p_mode = true;
  bool initialised = false;
  bool subscription_initialised = false;
  bool authority = false;
  bool mode_set = false;
  T_DjiFlightControllerJoystickMode mode{};
  std::vector<T_DjiFlightControllerJoystickCommand> actions;
  std::vector<std::string> calls;  // in order
  std::map<int, int> subscribed;   // topic -> frequency
  T_DjiFcSubscriptionQuaternion quaternion{1, 0, 0, 0};
  T_DjiFcSubscriptionVelocity velocity{};
  T_DjiFcSubscriptionPositionFused position{};
  T_DjiFcSubscriptionAltitudeFused altitude = 0;
  T_DjiFcSubscriptionBatteryInfo battery{};
  T_DjiFcSubscriptionFlightStatus flight_status = 1;
};

State& state();
void reset();

}  // namespace flyco::fake_psdk
