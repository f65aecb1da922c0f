// SPDX-License-Identifier: Apache-2.0
#pragma once
// The ground station's answer to one request message, whatever carried it: decode, drop what
// is corrupt or stale, predict, encode. GroundService runs it behind the DDS topics; flyco-sim
// behind an in-process link in lockstep. Stale means a request id at or just below the newest
// one answered (a duplicate, or one overtaken in a retransmit queue); an id far below it is a
// restarted drone and starts a new sequence.
#include <cstdint>
#include <span>
#include <vector>

#include "flyco/prediction/predictor.hpp"

namespace flyco::ground {

struct ResponderStats {
  std::uint64_t received = 0, answered = 0, rejected_corrupt = 0, rejected_stale = 0, predictor_failures = 0;
  double last_compute_ms = 0;
};

class RequestResponder {
 public:
  explicit RequestResponder(prediction::Predictor& predictor) : predictor_(predictor) {}
  // True with the encoded response in `out` when the request is answered (a predictor failure
  // is answered too, with its message); false, counted and logged, when it is dropped.
  // `packet` only names the message in the log.
  bool answer(std::span<const std::uint8_t> request, std::uint64_t packet, std::vector<std::uint8_t>& out);
  const ResponderStats& stats() const { return stats_; }
  // The answer was not delivered after all (the transport failed): not counted as answered.
  void unanswer() { --stats_.answered; }

 private:
  prediction::Predictor& predictor_;
  ResponderStats stats_;
  std::uint64_t newest_answered_ = 0;
};

}  // namespace flyco::ground
