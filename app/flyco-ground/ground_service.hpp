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
#include "flyco/prediction/predictor.hpp"

namespace flyco::ground {

struct GroundServiceStats {
  std::uint64_t received = 0, answered = 0, rejected_corrupt = 0, rejected_stale = 0, predictor_failures = 0;
  double last_compute_ms = 0;
};

class GroundService {
 public:
  GroundService(prediction::Predictor& predictor, platform::dds::PacketReader& requests, platform::dds::PacketWriter& responses);
  // Handles at most one message, waiting up to `timeout` for it; true when one was handled.
  bool serve_once(std::chrono::milliseconds timeout);
  const GroundServiceStats& stats() const { return stats_; }

 private:
  prediction::Predictor& predictor_;
  platform::dds::PacketReader& requests_;
  platform::dds::PacketWriter& responses_;
  GroundServiceStats stats_;
  std::uint64_t newest_answered_ = 0;
  platform::dds::ReceivedPacket packet_;
  std::vector<std::uint8_t> out_;
};

}  // namespace flyco::ground
