// SPDX-License-Identifier: Apache-2.0
#pragma once
// The ground station's prediction service: takes a request off the link, predicts, answers.
// Every message that is not a well-formed, new request is counted, logged with its id and
// dropped; the service never stops for one. Stale means a request id at or just below the
// newest one answered (a duplicate, or one overtaken in a retransmit queue); an id far below
// it is a restarted drone and starts a new sequence.
#include <chrono>
#include <cstdint>

#include "flyco/platform/dds/dds_link.hpp"
#include "flyco/prediction/ground_telemetry.hpp"
#include "flyco/prediction/predictor.hpp"

namespace flyco::ground {

struct GroundServiceStats {
  std::uint64_t received = 0, answered = 0, rejected_corrupt = 0, rejected_stale = 0, predictor_failures = 0;
  double last_compute_ms = 0;
  std::uint64_t telemetry_received = 0, telemetry_rejected = 0;
};

class GroundService {
 public:
  GroundService(prediction::Predictor& predictor, platform::dds::PacketReader& requests, platform::dds::PacketWriter& responses);
  // Also reads the drone's telemetry (the live view's source) between requests.
  void attach_telemetry(platform::dds::PacketReader& telemetry) { telemetry_ = &telemetry; }
  // Takes the telemetry waiting, then handles at most one request, waiting up to `timeout`
  // for it; true when a request was handled.
  bool serve_once(std::chrono::milliseconds timeout);
  const GroundServiceStats& stats() const { return stats_; }
  const prediction::GroundTelemetry& last_telemetry() const { return last_telemetry_; }
  std::uint32_t telemetry_deadline_misses() const { return telemetry_ != nullptr ? telemetry_->deadline_misses() : 0; }

 private:
  prediction::Predictor& predictor_;
  platform::dds::PacketReader& requests_;
  platform::dds::PacketWriter& responses_;
  platform::dds::PacketReader* telemetry_ = nullptr;
  prediction::GroundTelemetry last_telemetry_;
  GroundServiceStats stats_;
  std::uint64_t newest_answered_ = 0;
  platform::dds::ReceivedPacket packet_;
  std::vector<std::uint8_t> out_;
};

}  // namespace flyco::ground
