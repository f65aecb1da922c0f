// SPDX-License-Identifier: Apache-2.0
#pragma once
// The ground station's prediction service over DDS: takes a request off the link, has the
// RequestResponder answer it (request_responder.hpp: corrupt and stale ones are counted,
// logged and dropped), sends the answer. The service never stops for a bad message.
#include <chrono>
#include <cstdint>

#include "flyco/platform/dds/dds_link.hpp"
#include "flyco/prediction/ground_telemetry.hpp"
#include "request_responder.hpp"
#include "flyco/prediction/predictor.hpp"

namespace flyco::ground {

struct GroundServiceStats : ResponderStats {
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
  GroundServiceStats stats() const {
    GroundServiceStats s = stats_;
    static_cast<ResponderStats&>(s) = responder_.stats();
    return s;
  }
  const prediction::GroundTelemetry& last_telemetry() const { return last_telemetry_; }
  std::uint32_t telemetry_deadline_misses() const { return telemetry_ != nullptr ? telemetry_->deadline_misses() : 0; }

 private:
  RequestResponder responder_;
  platform::dds::PacketReader& requests_;
  platform::dds::PacketWriter& responses_;
  platform::dds::PacketReader* telemetry_ = nullptr;
  prediction::GroundTelemetry last_telemetry_;
  GroundServiceStats stats_;
  platform::dds::ReceivedPacket packet_;
  std::vector<std::uint8_t> out_;
};

}  // namespace flyco::ground
