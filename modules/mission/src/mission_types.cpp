// SPDX-License-Identifier: Apache-2.0
#include "flyco/mission/mission_types.hpp"

namespace flyco::mission {

const char* to_string(MissionState s) {
  switch (s) {
    case MissionState::kIdle: return "idle";
    case MissionState::kPromptReceived: return "prompt-received";
    case MissionState::kTakingOff: return "taking-off";
    case MissionState::kScanning: return "scanning";
    case MissionState::kPaused: return "paused";
    case MissionState::kHolding: return "holding";
    case MissionState::kReturning: return "returning";
    case MissionState::kLanding: return "landing";
    case MissionState::kDelivering: return "delivering";
    case MissionState::kDone: return "done";
  }
  return "?";
}

const char* to_string(FlightAction a) {
  switch (a) {
    case FlightAction::kStayOnGround: return "stay-on-ground";
    case FlightAction::kTakeOff: return "take-off";
    case FlightAction::kFollowRoute: return "follow-route";
    case FlightAction::kHover: return "hover";
    case FlightAction::kReturnHome: return "return-home";
    case FlightAction::kLand: return "land";
  }
  return "?";
}

const char* to_string(Reason r) {
  switch (r) {
    case Reason::kNone: return "none";
    case Reason::kPromptAccepted: return "prompt accepted";
    case Reason::kAirborne: return "airborne";
    case Reason::kScanComplete: return "predicted surface covered and prediction settled";
    case Reason::kNothingReachable: return "no reachable viewpoint left";
    case Reason::kPausedFromGround: return "paused from the ground";
    case Reason::kResumedFromGround: return "resumed from the ground";
    case Reason::kAbortedFromGround: return "aborted from the ground";
    case Reason::kLinkLost: return "ground link down past its limit";
    case Reason::kLinkBack: return "ground link back";
    case Reason::kBatteryLow: return "battery below the return reserve";
    case Reason::kBatteryCritical: return "battery critical";
    case Reason::kLidarTimeout: return "no LiDAR scan within the sensor timeout";
    case Reason::kCameraTimeout: return "no camera frame within the sensor timeout";
    case Reason::kTelemetryTimeout: return "no valid flight-controller telemetry within the sensor timeout";
    case Reason::kPlannerFailed: return "no safe trajectory";
    case Reason::kPlannerBack: return "safe trajectory again";
    case Reason::kNoProgressHome: return "no progress towards the take-off point";
    case Reason::kGeofence: return "outside the geofence";
    case Reason::kTargetNotFound: return "target never found";
    case Reason::kScanTimeLimit: return "scan time limit reached";
    case Reason::kTakeOffFailed: return "take-off failed";
    case Reason::kArrivedHome: return "over the take-off point";
    case Reason::kLanded: return "landed";
    case Reason::kDelivered: return "delivery written";
    case Reason::kDeliveryFailed: return "delivery failed";
    case Reason::kCoverageSaturated: return "coverage saturated";
  }
  return "?";
}

}  // namespace flyco::mission
