// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mission's vocabulary: where it stands, what it asks the flight layer to do, what the
// ground may ask of it, and why it ended a phase. Plain enums with fixed names, so the state
// machine, its log and the ground station's display agree without allocating.
#include <cstdint>

namespace flyco::mission {

enum class MissionState : std::uint8_t {
  kIdle,            // on the ground, waiting for a prompt
  kPromptReceived,  // prompt accepted; authority and take-off requested
  kTakingOff,       // climbing to the scan start
  kScanning,        // the perception -> prediction -> planning loop flies the route
  kPaused,          // hovering because the ground asked
  kHolding,         // hovering because a failsafe waits for something to come back
  kReturning,       // flying back over the take-off point
  kLanding,
  kDelivering,      // on the ground, writing the delivery folder
  kDone,            // terminal
};

// What the flight layer does while the mission is in a state.
enum class FlightAction : std::uint8_t {
  kStayOnGround,
  kTakeOff,
  kFollowRoute,  // local planner on the global route
  kHover,        // hold position
  kReturnHome,   // fly to above the take-off point, then hover
  kLand,         // land where it is
};

enum class GroundCommand : std::uint8_t { kNone, kPause, kResume, kAbort };

// Why a transition happened; also the mission's outcome (the reason scanning ended).
enum class Reason : std::uint8_t {
  kNone,
  kPromptAccepted,
  kAirborne,
  kScanComplete,       // predicted surface covered and the prediction settled
  kNothingReachable,   // the planner has no viewpoint left to fly to
  kPausedFromGround,
  kResumedFromGround,
  kAbortedFromGround,
  kLinkLost,           // the ground link stayed down past the limit
  kLinkBack,
  kBatteryLow,         // below the return reserve
  kBatteryCritical,    // below what a return needs: land where it is
  kLidarTimeout,       // no scan: obstacles unseen, land where it is
  kCameraTimeout,      // no frame: nothing to scan, return
  kTelemetryTimeout,   // no (finite) flight controller state
  kPlannerFailed,      // no safe trajectory: hover, then land
  kPlannerBack,
  kNoProgressHome,     // the return got no closer to the take-off point for too long: land
  kGeofence,
  kTargetNotFound,
  kScanTimeLimit,      // scanned for max_scan_s
  kTakeOffFailed,
  kArrivedHome,
  kLanded,
  kDelivered,
  kDeliveryFailed,
  kCoverageSaturated,  // the predicted surface mostly covered and the coverage no longer rising
};

const char* to_string(MissionState s);
const char* to_string(FlightAction a);
const char* to_string(Reason r);

}  // namespace flyco::mission
