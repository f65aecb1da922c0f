// SPDX-License-Identifier: Apache-2.0
// The lockstep ground link's request recording (flyco-sim --record-requests): each request sent
// is written as its wire bytes, named by its id, whatever the ground answers; a folder that
// cannot be written ends the recording, not the flight.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "flyco/prediction/wire_codec.hpp"
#include "sim_ground_link.hpp"

namespace flyco::sim_app {
namespace {

class RefusingPredictor final : public prediction::Predictor {
 public:
  std::string name() const override { return "refusing"; }
  platform::Status predict(const prediction::PredictionRequest&, prediction::PredictedSurface&) override {
    return platform::Status::error("no prediction in this test");
  }
};

std::vector<std::uint8_t> request_bytes(std::uint64_t id) {
  prediction::PredictionRequest r;
  r.request_id = id;
  r.text = "scan the shed";
  for (int i = 0; i < 64; ++i) r.points.emplace_back(0.01F * float(i), 0.5F, -0.25F);
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(prediction::encode_request(r, bytes).is_ok());
  return bytes;
}

TEST(SimGroundLink, RecordsEachRequestAsItsWireBytesNamedByItsId) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "recorded_requests";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  platform::MonotonicClock clock;
  RefusingPredictor predictor;
  SimGroundLink link(clock, predictor);
  link.record_requests(dir);
  const std::vector<std::uint8_t> first = request_bytes(7), second = request_bytes(8);
  ASSERT_TRUE(link.send_request(first).is_ok());
  ASSERT_TRUE(link.send_request(second).is_ok());
  for (const auto& [id, bytes] : {std::pair{7, first}, std::pair{8, second}}) {
    std::ifstream in(dir / ("request-" + std::to_string(id) + ".req"), std::ios::binary);
    ASSERT_TRUE(in.good()) << "request " << id;
    const std::vector<std::uint8_t> kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(kept, bytes) << "request " << id;
  }
  EXPECT_EQ(link.ground_stats().received, 2U) << "recorded and still answered";
}

TEST(SimGroundLink, AFolderThatCannotBeWrittenEndsTheRecordingNotTheLink) {
  platform::MonotonicClock clock;
  RefusingPredictor predictor;
  SimGroundLink link(clock, predictor);
  link.record_requests("/nonexistent/flyco/requests");
  EXPECT_TRUE(link.send_request(request_bytes(1)).is_ok());
  EXPECT_TRUE(link.send_request(request_bytes(2)).is_ok());
  EXPECT_EQ(link.ground_stats().received, 2U);
}

}  // namespace
}  // namespace flyco::sim_app
