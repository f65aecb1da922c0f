// SPDX-License-Identifier: Apache-2.0
#pragma once
// The drone's state for the ground station's live view, on the ground link's telemetry topic
// (best effort, keep-last 1, a deadline: a gap shows as a missed deadline, not as a stall).
// One fixed 64-byte little-endian record:
//   u32 magic "FYTM" | u16 version (1) | u16 reserved | i64 t_sample_ns | f32 position[3] (m,
//   world ENU) | f32 velocity[3] (m/s) | f32 yaw (rad) | f32 battery (0..1) | f32 coverage
//   (0..1) | u8 mission state | u8 prediction source | u16 reserved | u32 prediction request id
//   | u32 reserved
#include <array>
#include <cstdint>
#include <span>

#include "flyco/platform/status.hpp"

namespace flyco::prediction {

struct GroundTelemetry {
  std::int64_t t_sample_ns = 0;
  std::array<float, 3> position{};
  std::array<float, 3> velocity{};
  float yaw = 0;
  float battery = 0;
  float coverage = 0;
  std::uint8_t mission_state = 0;
  std::uint8_t prediction_source = 0;  // PredictionSource
  std::uint32_t prediction_request = 0;
};

inline constexpr std::size_t kTelemetryBytes = 64;

void encode_telemetry(const GroundTelemetry& t, std::array<std::uint8_t, kTelemetryBytes>& out);
// Refuses a record of the wrong size, magic or version, a non-finite number, or a battery or
// coverage outside 0..1, naming which; `out` is untouched then.
platform::Status decode_telemetry(std::span<const std::uint8_t> bytes, GroundTelemetry& out);

}  // namespace flyco::prediction
