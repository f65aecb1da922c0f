// SPDX-License-Identifier: Apache-2.0
#include "ground_service.hpp"

#include "flyco/platform/log.hpp"
#include "flyco/prediction/wire_codec.hpp"

namespace flyco::ground {

GroundService::GroundService(prediction::Predictor& predictor, platform::dds::PacketReader& requests,
                             platform::dds::PacketWriter& responses)
    : responder_(predictor), requests_(requests), responses_(responses) {}

bool GroundService::serve_once(std::chrono::milliseconds timeout) {
  while (telemetry_ != nullptr && telemetry_->take(packet_, std::chrono::milliseconds(0))) {
    if (auto s = prediction::decode_telemetry(packet_.payload, last_telemetry_); !s.is_ok()) {
      ++stats_.telemetry_rejected;
      FLYCO_LOG_WARN("ground", "telemetry packet %llu rejected: %s", static_cast<unsigned long long>(packet_.sequence),
                     s.message().c_str());
    } else {
      ++stats_.telemetry_received;
    }
  }
  if (!requests_.take(packet_, timeout)) return false;
  if (!responder_.answer(packet_.payload, packet_.sequence, out_)) return true;
  const auto now = std::chrono::steady_clock::now().time_since_epoch();
  if (auto s = responses_.write(out_, std::chrono::duration_cast<std::chrono::nanoseconds>(now).count()); !s.is_ok()) {
    responder_.unanswer();
    FLYCO_LOG_WARN("ground", "packet %llu: response not sent: %s", static_cast<unsigned long long>(packet_.sequence),
                   s.message().c_str());
  }
  return true;
}

}  // namespace flyco::ground
