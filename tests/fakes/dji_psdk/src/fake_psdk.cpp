// SPDX-License-Identifier: Apache-2.0
// The fake PSDK functions: just those FlyCo's adapter calls.
#include <cstring>

#include "fake_psdk_state.hpp"

namespace flyco::fake_psdk {
State& state() {
  static State s;
  return s;
}
void reset() { state() = State{}; }
}  // namespace flyco::fake_psdk

using flyco::fake_psdk::state;

namespace {

std::size_t topic_size(E_DjiFcSubscriptionTopic t) {
  switch (t) {
    case DJI_FC_SUBSCRIPTION_TOPIC_QUATERNION: return sizeof(T_DjiFcSubscriptionQuaternion);
    case DJI_FC_SUBSCRIPTION_TOPIC_VELOCITY: return sizeof(T_DjiFcSubscriptionVelocity);
    case DJI_FC_SUBSCRIPTION_TOPIC_POSITION_FUSED: return sizeof(T_DjiFcSubscriptionPositionFused);
    case DJI_FC_SUBSCRIPTION_TOPIC_ALTITUDE_FUSED: return sizeof(T_DjiFcSubscriptionAltitudeFused);
    case DJI_FC_SUBSCRIPTION_TOPIC_BATTERY_INFO: return sizeof(T_DjiFcSubscriptionBatteryInfo);
    case DJI_FC_SUBSCRIPTION_TOPIC_STATUS_FLIGHT: return sizeof(T_DjiFcSubscriptionFlightStatus);
  }
  return 0;
}

}  // namespace

extern "C" {

T_DjiReturnCode DjiFlightController_Init(T_DjiFlightControllerRidInfo) {
  state().calls.push_back("FlightController_Init");
  state().initialised = true;
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}
T_DjiReturnCode DjiFlightController_DeInit(void) {
  state().calls.push_back("FlightController_DeInit");
  state().initialised = false;
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}
T_DjiReturnCode DjiFlightController_ObtainJoystickCtrlAuthority(void) {
  state().calls.push_back("ObtainJoystickCtrlAuthority");
  if (!state().initialised || !state().rc_in_p_mode) return FLYCO_FAKE_PSDK_ERROR_REFUSED;
  state().authority = true;
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}
T_DjiReturnCode DjiFlightController_ReleaseJoystickCtrlAuthority(void) {
  state().calls.push_back("ReleaseJoystickCtrlAuthority");
  state().authority = false;
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}
void DjiFlightController_SetJoystickMode(T_DjiFlightControllerJoystickMode mode) {
  state().calls.push_back("SetJoystickMode");
  state().mode = mode;
  state().mode_set = true;
}
T_DjiReturnCode DjiFlightController_ExecuteJoystickAction(T_DjiFlightControllerJoystickCommand c) {
  if (!state().authority || !state().mode_set) return FLYCO_FAKE_PSDK_ERROR_NO_AUTHORITY;
  state().actions.push_back(c);
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}
T_DjiReturnCode DjiFlightController_StartTakeoff(void) {
  state().calls.push_back("StartTakeoff");
  return state().authority ? DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS : FLYCO_FAKE_PSDK_ERROR_NO_AUTHORITY;
}
T_DjiReturnCode DjiFlightController_StartLanding(void) {
  state().calls.push_back("StartLanding");
  return state().authority ? DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS : FLYCO_FAKE_PSDK_ERROR_NO_AUTHORITY;
}
T_DjiReturnCode DjiFlightController_ExecuteEmergencyBrakeAction(void) {
  state().calls.push_back("ExecuteEmergencyBrakeAction");
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}
T_DjiReturnCode DjiFlightController_CancelEmergencyBrakeAction(void) {
  state().calls.push_back("CancelEmergencyBrakeAction");
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}

T_DjiReturnCode DjiFcSubscription_Init(void) {
  state().calls.push_back("FcSubscription_Init");
  state().subscription_initialised = true;
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}
T_DjiReturnCode DjiFcSubscription_DeInit(void) {
  state().calls.push_back("FcSubscription_DeInit");
  state().subscription_initialised = false;
  state().subscribed.clear();
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}
T_DjiReturnCode DjiFcSubscription_SubscribeTopic(E_DjiFcSubscriptionTopic topic, E_DjiDataSubscriptionTopicFreq freq,
                                                 DjiReceiveDataOfTopicCallback) {
  auto& s = state();
  if (!s.subscription_initialised || s.subscribed.count(topic)) return FLYCO_FAKE_PSDK_ERROR_REFUSED;
  s.subscribed[topic] = freq;
  std::map<int, std::size_t> bytes;
  for (const auto& [t, f] : s.subscribed) bytes[f] += topic_size(static_cast<E_DjiFcSubscriptionTopic>(t));
  if (bytes.size() > 4) return FLYCO_FAKE_PSDK_ERROR_REFUSED;
  for (const auto& [f, b] : bytes)
    if (b > 242) return FLYCO_FAKE_PSDK_ERROR_REFUSED;
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}
T_DjiReturnCode DjiFcSubscription_GetLatestValueOfTopic(E_DjiFcSubscriptionTopic topic, uint8_t* data, uint32_t size,
                                                        T_DjiDataTimestamp* timestamp) {
  auto& s = state();
  if (!s.subscribed.count(topic) || size != topic_size(topic)) return FLYCO_FAKE_PSDK_ERROR_REFUSED;
  const void* src = nullptr;
  switch (topic) {
    case DJI_FC_SUBSCRIPTION_TOPIC_QUATERNION: src = &s.quaternion; break;
    case DJI_FC_SUBSCRIPTION_TOPIC_VELOCITY: src = &s.velocity; break;
    case DJI_FC_SUBSCRIPTION_TOPIC_POSITION_FUSED: src = &s.position; break;
    case DJI_FC_SUBSCRIPTION_TOPIC_ALTITUDE_FUSED: src = &s.altitude; break;
    case DJI_FC_SUBSCRIPTION_TOPIC_BATTERY_INFO: src = &s.battery; break;
    case DJI_FC_SUBSCRIPTION_TOPIC_STATUS_FLIGHT: src = &s.flight_status; break;
  }
  std::memcpy(data, src, size);
  if (timestamp != nullptr) *timestamp = T_DjiDataTimestamp{0, 0};
  return DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS;
}

}  // extern "C"
