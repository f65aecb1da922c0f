// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/ground_telemetry.hpp"

#include <cmath>
#include <cstring>
#include <string>

namespace flyco::prediction {

namespace {
constexpr std::uint32_t kMagic = 0x4D545946;  // "FYTM"
constexpr std::uint16_t kVersion = 1;

template <class T>
void put(std::uint8_t* p, std::size_t& at, T v) {
  std::memcpy(p + at, &v, sizeof(T));
  at += sizeof(T);
}
template <class T>
T get(const std::uint8_t* p, std::size_t& at) {
  T v;
  std::memcpy(&v, p + at, sizeof(T));
  at += sizeof(T);
  return v;
}
}  // namespace

void encode_telemetry(const GroundTelemetry& t, std::array<std::uint8_t, kTelemetryBytes>& out) {
  out.fill(0);
  std::size_t at = 0;
  put(out.data(), at, kMagic);
  put(out.data(), at, kVersion);
  put(out.data(), at, std::uint16_t{0});
  put(out.data(), at, t.t_sample_ns);
  for (float v : t.position) put(out.data(), at, v);
  for (float v : t.velocity) put(out.data(), at, v);
  put(out.data(), at, t.yaw);
  put(out.data(), at, t.battery);
  put(out.data(), at, t.coverage);
  put(out.data(), at, t.mission_state);
  put(out.data(), at, t.prediction_source);
  put(out.data(), at, std::uint16_t{0});
  put(out.data(), at, t.prediction_request);
}

platform::Status decode_telemetry(std::span<const std::uint8_t> bytes, GroundTelemetry& out) {
  using platform::Status;
  if (bytes.size() != kTelemetryBytes) {
    return Status::error("telemetry: " + std::to_string(bytes.size()) + " bytes, a record has 64");
  }
  std::size_t at = 0;
  const auto* p = bytes.data();
  if (get<std::uint32_t>(p, at) != kMagic) return Status::error("telemetry: wrong magic");
  if (get<std::uint16_t>(p, at) != kVersion) return Status::error("telemetry: unsupported version");
  at += 2;
  GroundTelemetry t;
  t.t_sample_ns = get<std::int64_t>(p, at);
  for (float& v : t.position) v = get<float>(p, at);
  for (float& v : t.velocity) v = get<float>(p, at);
  t.yaw = get<float>(p, at);
  t.battery = get<float>(p, at);
  t.coverage = get<float>(p, at);
  t.mission_state = get<std::uint8_t>(p, at);
  t.prediction_source = get<std::uint8_t>(p, at);
  at += 2;
  t.prediction_request = get<std::uint32_t>(p, at);
  const float all[] = {t.position[0], t.position[1], t.position[2], t.velocity[0], t.velocity[1], t.velocity[2],
                       t.yaw,         t.battery,     t.coverage};
  const char* names[] = {"position", "position", "position", "velocity", "velocity", "velocity", "yaw", "battery", "coverage"};
  for (std::size_t i = 0; i < 9; ++i) {
    if (!std::isfinite(all[i])) return Status::error(std::string("telemetry: ") + names[i] + " is not finite");
  }
  if (t.battery < 0 || t.battery > 1) return Status::error("telemetry: battery outside 0..1");
  if (t.coverage < 0 || t.coverage > 1) return Status::error("telemetry: coverage outside 0..1");
  if (t.prediction_source > 2) return Status::error("telemetry: unknown prediction source");
  out = t;
  return Status::ok();
}

}  // namespace flyco::prediction
