// SPDX-License-Identifier: Apache-2.0
// The telemetry record for the ground station: a round trip, and refusal of every wrong size,
// a bad magic, non-finite numbers and out-of-range shares.
#include <gtest/gtest.h>

#include <cmath>

#include "flyco/prediction/ground_telemetry.hpp"

namespace flyco::prediction {
namespace {

GroundTelemetry sample() {
  GroundTelemetry t;
  t.t_sample_ns = 123456789012;
  t.position = {1.5F, -2.0F, 12.25F};
  t.velocity = {0.5F, 0.0F, -0.25F};
  t.yaw = 1.2F;
  t.battery = 0.64F;
  t.coverage = 0.42F;
  t.mission_state = 3;
  t.prediction_source = 1;
  t.prediction_request = 77;
  return t;
}

TEST(GroundTelemetry, RoundTrips) {
  std::array<std::uint8_t, kTelemetryBytes> bytes{};
  encode_telemetry(sample(), bytes);
  GroundTelemetry out;
  ASSERT_TRUE(decode_telemetry(bytes, out).is_ok());
  EXPECT_EQ(out.t_sample_ns, 123456789012);
  EXPECT_EQ(out.position, sample().position);
  EXPECT_EQ(out.velocity, sample().velocity);
  EXPECT_FLOAT_EQ(out.battery, 0.64F);
  EXPECT_EQ(out.mission_state, 3);
  EXPECT_EQ(out.prediction_request, 77U);
}

TEST(GroundTelemetry, RefusesBadRecordsAndLeavesTheOutputAlone) {
  std::array<std::uint8_t, kTelemetryBytes> bytes{};
  encode_telemetry(sample(), bytes);
  GroundTelemetry out;
  out.mission_state = 9;
  for (std::size_t n = 0; n < kTelemetryBytes; ++n) EXPECT_FALSE(decode_telemetry(std::span(bytes).first(n), out).is_ok());
  auto bad = bytes;
  bad[0] = 'X';
  EXPECT_NE(decode_telemetry(bad, out).message().find("magic"), std::string::npos);
  GroundTelemetry t = sample();
  t.position[1] = std::nanf("");
  encode_telemetry(t, bad);
  EXPECT_NE(decode_telemetry(bad, out).message().find("position"), std::string::npos);
  t = sample();
  t.battery = 1.5F;
  encode_telemetry(t, bad);
  EXPECT_NE(decode_telemetry(bad, out).message().find("battery"), std::string::npos);
  EXPECT_EQ(out.mission_state, 9) << "untouched";
}

}  // namespace
}  // namespace flyco::prediction
