// SPDX-License-Identifier: Apache-2.0
#pragma once
// The onboard prediction client (paper: prediction runs on the ground station, "not strictly
// latency-critical, empirically below 1 s is acceptable"): requests at about 1 Hz or as soon
// as enough new target voxels arrived, one in flight at a time, each with an id and a
// deadline. A response is taken only if it decodes, answers the request in flight and echoes
// its normalisation; anything else is counted and logged and changes nothing.
//
// Fallback: after `timeouts_to_fallback` missed deadlines in a row (or a send that fails) the
// client runs the onboard predictor itself on the latest request, at the lower fallback rate,
// and keeps sending requests so it notices the link come back; the first good response
// switches it back. Both paths publish the same PublishedPrediction, so the planner does not
// care which one answered.
//
// Thread: one (the prediction thread, low priority); step() at ~10 Hz. Not for a real-time
// thread: encoding, the fallback predictor and DDS allocate.
#include <atomic>
#include <functional>
#include <limits>
#include <memory>

#include "flyco/platform/clock.hpp"
#include "flyco/prediction/prediction_link.hpp"
#include "flyco/prediction/predictor.hpp"

namespace flyco::prediction {

struct PredictionClientConfig {
  platform::Nanos request_period{std::chrono::seconds(1)};
  std::uint64_t new_voxels_trigger = 2000;  // ask early when this many target voxels are new
  platform::Nanos response_timeout{std::chrono::milliseconds(1500)};
  platform::Nanos fallback_period{std::chrono::seconds(3)};  // onboard predictor rate
  int timeouts_to_fallback = 2;
};

enum class PredictionSource : std::uint8_t { kNone, kGround, kOnboard };
const char* to_string(PredictionSource s);

struct PublishedPrediction {
  std::uint64_t request_id = 0;
  PredictionSource source = PredictionSource::kNone;
  platform::Nanos t_request{0};  // stack clock, when the request was built
  platform::Nanos latency{0};    // request built -> surface published
  PredictedSurface surface;      // world frame
};

struct PredictionClientStats {
  std::uint64_t requests_sent = 0, send_failures = 0, build_failures = 0;
  std::uint64_t responses_accepted = 0, rejected_corrupt = 0, rejected_stale = 0, ground_failures = 0;
  std::uint64_t timeouts = 0, fallback_runs = 0, fallback_failures = 0;
  std::uint64_t switches_to_fallback = 0, switches_to_ground = 0;
  bool on_fallback = false;
};

class PredictionClient {
 public:
  // Builds the next request (id given) from the current target map and frames; an error (too
  // few target points, no frame yet) skips this turn.
  using RequestSource = std::function<platform::Status(std::uint64_t id, PredictionRequest& out)>;

  PredictionClient(PredictionClientConfig config, PredictionLink& link, Predictor& fallback, RequestSource source);

  // `target_version` grows with every new target voxel (TargetMap::version()).
  void step(platform::Nanos now, std::uint64_t target_version);

  const PredictionClientStats& stats() const { return stats_; }
  // The newest surface, from whichever path; any thread may read it (null before the first).
  // A shared pointer handed over atomically: the surface is a few hundred kilobytes, published
  // about once a second, read by the global planner at 1 Hz.
  std::shared_ptr<const PublishedPrediction> latest() const { return latest_.load(std::memory_order_acquire); }

 private:
  void take_responses(platform::Nanos now);
  void accept(const std::vector<std::uint8_t>& bytes, platform::Nanos now);
  void send_request(platform::Nanos now, std::uint64_t target_version);
  void run_fallback(platform::Nanos now);
  void publish(std::uint64_t id, PredictionSource source, platform::Nanos t_request, platform::Nanos now, PredictedSurface surface,
               const Normalisation& n);
  void enter_fallback(const char* why);

  PredictionClientConfig config_;
  PredictionLink& link_;
  Predictor& fallback_;
  RequestSource source_;
  PredictionClientStats stats_;
  std::atomic<std::shared_ptr<const PublishedPrediction>> latest_;

  std::uint64_t next_id_ = 1;
  PredictionRequest last_request_;  // the newest built: the fallback predicts from it
  bool have_request_ = false;
  bool in_flight_ = false;
  std::uint64_t in_flight_id_ = 0;
  platform::Nanos in_flight_since_{0};
  platform::Nanos last_request_time_{std::numeric_limits<std::int64_t>::min() / 2};
  platform::Nanos last_fallback_time_{std::numeric_limits<std::int64_t>::min() / 2};
  std::uint64_t version_at_request_ = 0;
  int consecutive_timeouts_ = 0;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace flyco::prediction
