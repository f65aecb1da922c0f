// SPDX-License-Identifier: Apache-2.0
#include "request_responder.hpp"

#include <chrono>

#include "flyco/platform/log.hpp"
#include "flyco/prediction/wire_codec.hpp"

namespace flyco::ground {

namespace {
constexpr std::uint64_t kReorderWindow = 64;  // ids this far below the newest are late copies
}

bool RequestResponder::answer(std::span<const std::uint8_t> bytes, std::uint64_t packet, std::vector<std::uint8_t>& out) {
  ++stats_.received;
  prediction::PredictionRequest request;
  if (auto s = prediction::decode_request(bytes, request); !s.is_ok()) {
    ++stats_.rejected_corrupt;
    std::uint64_t id = 0;
    prediction::peek_message(bytes, id);
    FLYCO_LOG_WARN("ground", "request rejected (packet %llu, id %llu, %zu bytes): %s", static_cast<unsigned long long>(packet),
                   static_cast<unsigned long long>(id), bytes.size(), s.message().c_str());
    return false;
  }
  if (request.request_id <= newest_answered_ && request.request_id + kReorderWindow > newest_answered_) {
    ++stats_.rejected_stale;
    FLYCO_LOG_WARN("ground", "request %llu discarded as stale (newest answered: %llu)",
                   static_cast<unsigned long long>(request.request_id), static_cast<unsigned long long>(newest_answered_));
    return false;
  }
  newest_answered_ = request.request_id;
  prediction::PredictionResponse response;
  response.request_id = request.request_id;
  response.normalisation = request.normalisation;
  response.predictor = predictor_.name();
  const auto t0 = std::chrono::steady_clock::now();
  if (auto s = predictor_.predict(request, response.surface); !s.is_ok()) {
    ++stats_.predictor_failures;
    response.status = prediction::ResponseStatus::kPredictorFailed;
    response.message = s.message().substr(0, 1024);
    response.surface = {};
    FLYCO_LOG_WARN("ground", "request %llu: %s", static_cast<unsigned long long>(request.request_id), s.message().c_str());
  }
  stats_.last_compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  response.compute_ms = float(stats_.last_compute_ms);
  if (auto s = prediction::encode_response(response, out); !s.is_ok()) {
    ++stats_.predictor_failures;
    FLYCO_LOG_ERROR("ground", "request %llu: response not encodable: %s", static_cast<unsigned long long>(request.request_id),
                    s.message().c_str());
    return false;
  }
  ++stats_.answered;
  FLYCO_LOG_INFO("ground", "request %llu: %zu points in, %zu points and %zu triangles out, %.1f ms, %zu bytes",
                 static_cast<unsigned long long>(request.request_id), request.points.size(), response.surface.points.size(),
                 response.surface.triangles.size(), stats_.last_compute_ms, out.size());
  return true;
}

}  // namespace flyco::ground
