// SPDX-License-Identifier: Apache-2.0
#pragma once
// The onboard end of the ground link as the prediction client sees it: encoded requests out,
// encoded responses in. The DDS back end is in dds/; tests use an in-memory one.
#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "flyco/platform/status.hpp"

namespace flyco::prediction {

class PredictionLink {
 public:
  virtual ~PredictionLink() = default;
  virtual platform::Status send_request(std::span<const std::uint8_t> message) = 0;
  // One received response message into `out`, waiting up to `timeout`; false when none came.
  virtual bool receive_response(std::vector<std::uint8_t>& out, std::chrono::milliseconds timeout) = 0;
};

}  // namespace flyco::prediction
