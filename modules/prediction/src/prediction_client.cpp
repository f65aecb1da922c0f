// SPDX-License-Identifier: Apache-2.0
#include "flyco/prediction/prediction_client.hpp"

#include "flyco/platform/log.hpp"
#include "flyco/prediction/wire_codec.hpp"

namespace flyco::prediction {

using platform::Nanos;

const char* to_string(PredictionSource s) {
  switch (s) {
    case PredictionSource::kGround: return "ground";
    case PredictionSource::kOnboard: return "onboard";
    case PredictionSource::kNone: break;
  }
  return "none";
}

namespace {
double ms(Nanos d) { return double(d.count()) * 1e-6; }
}  // namespace

PredictionClient::PredictionClient(PredictionClientConfig config, PredictionLink& link, Predictor& fallback, RequestSource source)
    : config_(config), link_(link), fallback_(fallback), source_(std::move(source)) {}

void PredictionClient::step(Nanos now, std::uint64_t target_version) {
  take_responses(now);
  if (in_flight_ && now - in_flight_since_ > config_.response_timeout) {
    ++stats_.timeouts;
    in_flight_ = false;
    FLYCO_LOG_WARN("prediction", "request %llu: no response within %.0f ms", static_cast<unsigned long long>(in_flight_id_),
                   ms(config_.response_timeout));
    if (++consecutive_timeouts_ >= config_.timeouts_to_fallback) enter_fallback("responses missed their deadline");
  }
  const bool due = now - last_request_time_ >= config_.request_period ||
                   target_version - version_at_request_ >= config_.new_voxels_trigger;
  if (!in_flight_ && due) send_request(now, target_version);
  if (stats_.on_fallback && have_request_ && now - last_fallback_time_ >= config_.fallback_period) run_fallback(now);
}

void PredictionClient::take_responses(Nanos now) {
  while (link_.receive_response(bytes_, std::chrono::milliseconds(0))) accept(bytes_, now);
}

void PredictionClient::accept(const std::vector<std::uint8_t>& bytes, Nanos now) {
  PredictionResponse response;
  if (platform::Status s = decode_response(bytes, response); !s.is_ok()) {
    ++stats_.rejected_corrupt;
    FLYCO_LOG_WARN("prediction", "response rejected: %s", s.message().c_str());
    return;
  }
  // Only the answer to the request in flight counts: an older one (it missed its deadline, or
  // a duplicate) describes a target map the drone has moved on from.
  if (!in_flight_ || response.request_id != in_flight_id_ || response.request_id != last_request_.request_id) {
    ++stats_.rejected_stale;
    FLYCO_LOG_WARN("prediction", "response to request %llu discarded as stale (in flight: %s %llu)",
                   static_cast<unsigned long long>(response.request_id), in_flight_ ? "request" : "none",
                   static_cast<unsigned long long>(in_flight_id_));
    return;
  }
  const Normalisation& mine = last_request_.normalisation;
  if ((response.normalisation.centroid - mine.centroid).norm() > 1e-6 || std::abs(response.normalisation.scale - mine.scale) > 1e-9) {
    ++stats_.rejected_corrupt;
    FLYCO_LOG_WARN("prediction", "response %llu rejected: its normalisation is not the request's",
                   static_cast<unsigned long long>(response.request_id));
    return;
  }
  in_flight_ = false;
  consecutive_timeouts_ = 0;
  if (response.status != ResponseStatus::kOk) {
    ++stats_.ground_failures;
    FLYCO_LOG_WARN("prediction", "ground predictor failed on request %llu: %s", static_cast<unsigned long long>(response.request_id),
                   response.message.c_str());
    return;
  }
  ++stats_.responses_accepted;
  if (stats_.on_fallback) {
    stats_.on_fallback = false;
    ++stats_.switches_to_ground;
    FLYCO_LOG_INFO("prediction", "ground link back: using the ground predictor again");
  }
  publish(response.request_id, PredictionSource::kGround, in_flight_since_, now, std::move(response.surface), mine);
}

void PredictionClient::send_request(Nanos now, std::uint64_t target_version) {
  last_request_time_ = now;
  PredictionRequest request;
  const std::uint64_t id = next_id_++;
  if (platform::Status s = source_(id, request); !s.is_ok()) {
    ++stats_.build_failures;
    FLYCO_LOG_DEBUG("prediction", "no request this turn: %s", s.message().c_str());
    return;
  }
  request.request_id = id;
  if (platform::Status s = encode_request(request, bytes_); !s.is_ok()) {
    ++stats_.build_failures;
    FLYCO_LOG_WARN("prediction", "request %llu not encodable: %s", static_cast<unsigned long long>(id), s.message().c_str());
    return;
  }
  last_request_ = std::move(request);
  have_request_ = true;
  version_at_request_ = target_version;
  if (platform::Status s = link_.send_request(bytes_); !s.is_ok()) {
    ++stats_.send_failures;
    FLYCO_LOG_WARN("prediction", "request %llu not sent: %s", static_cast<unsigned long long>(id), s.message().c_str());
    enter_fallback("the link refused a request");
    return;
  }
  ++stats_.requests_sent;
  in_flight_ = true;
  in_flight_id_ = id;
  in_flight_since_ = now;
}

void PredictionClient::run_fallback(Nanos now) {
  last_fallback_time_ = now;
  PredictedSurface surface;
  if (platform::Status s = fallback_.predict(last_request_, surface); !s.is_ok()) {
    ++stats_.fallback_failures;
    FLYCO_LOG_WARN("prediction", "onboard predictor failed on request %llu: %s",
                   static_cast<unsigned long long>(last_request_.request_id), s.message().c_str());
    return;
  }
  ++stats_.fallback_runs;
  publish(last_request_.request_id, PredictionSource::kOnboard, now, now, std::move(surface), last_request_.normalisation);
}

void PredictionClient::publish(std::uint64_t id, PredictionSource source, Nanos t_request, Nanos now, PredictedSurface surface,
                               const Normalisation& n) {
  auto p = std::make_shared<PublishedPrediction>();
  p->request_id = id;
  p->source = source;
  p->t_request = t_request;
  p->latency = now - t_request;
  p->surface = std::move(surface);
  denormalise(n, p->surface);
  FLYCO_LOG_INFO("prediction", "surface from request %llu (%s): %zu points, %zu triangles, %.0f ms",
                 static_cast<unsigned long long>(id), to_string(source), p->surface.points.size(), p->surface.triangles.size(),
                 ms(p->latency));
  latest_.store(std::move(p), std::memory_order_release);
}

void PredictionClient::enter_fallback(const char* why) {
  if (stats_.on_fallback) return;
  stats_.on_fallback = true;
  ++stats_.switches_to_fallback;
  last_fallback_time_ = Nanos(std::numeric_limits<std::int64_t>::min() / 2);  // predict at once
  FLYCO_LOG_WARN("prediction", "falling back to the onboard predictor: %s", why);
}

}  // namespace flyco::prediction
