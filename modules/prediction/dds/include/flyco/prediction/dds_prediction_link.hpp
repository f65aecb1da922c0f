// SPDX-License-Identifier: Apache-2.0
#pragma once
// The prediction topics on the ground link (platform/dds), shared by the onboard client and
// flyco-ground: requests up, responses down, both reliable keep-last-1 with a lifespan, so
// DDS itself drops a message that waited past it in a retransmit queue.
#include <memory>

#include "flyco/platform/dds/dds_link.hpp"
#include "flyco/prediction/prediction_link.hpp"

namespace flyco::prediction {

inline constexpr const char* kRequestTopic = "flyco_prediction_request";
inline constexpr const char* kResponseTopic = "flyco_prediction_response";
inline constexpr const char* kTelemetryTopic = "flyco_telemetry";  // ground_telemetry.hpp records, ~10 Hz

inline platform::dds::TopicOptions telemetry_topic_options() {
  platform::dds::TopicOptions o;
  o.qos = platform::dds::TopicQos::kTelemetry;
  o.deadline = std::chrono::milliseconds(500);
  o.history = 32;  // the ground reads between predictions: ~3 s of records wait for it
  return o;
}

inline platform::dds::TopicOptions prediction_topic_options() {
  platform::dds::TopicOptions o;
  o.qos = platform::dds::TopicQos::kCommand;
  o.lifespan = std::chrono::milliseconds(2000);
  return o;
}

// Onboard side.
class DdsPredictionLink final : public PredictionLink {
 public:
  // The participant must outlive the link.
  static platform::Status create(platform::dds::Participant& participant, std::unique_ptr<DdsPredictionLink>& out);
  platform::Status send_request(std::span<const std::uint8_t> message) override;
  bool receive_response(std::vector<std::uint8_t>& out, std::chrono::milliseconds timeout) override;

 private:
  DdsPredictionLink() = default;
  std::unique_ptr<platform::dds::PacketWriter> requests_;
  std::unique_ptr<platform::dds::PacketReader> responses_;
  platform::dds::ReceivedPacket packet_;
};

}  // namespace flyco::prediction
