// SPDX-License-Identifier: Apache-2.0
#pragma once
// The ground station in lockstep: the ground service's own RequestResponder (decode, stale
// check, predictor, encode) behind an in-process link whose delays are simulated time: each
// answer arrives the link's round trip plus the predictor's compute time after its request.
// That compute time is either a fixed model (flyco-sim: a run is then the same on any host
// under any load) or, with none, what this host measured. DDS and the link emulator are left
// out because they run on wall time; the process test (tests/app/test_prediction_link.cpp)
// covers them. Outage windows drop every message
// sent or due inside them, as a dead 4G link would. Called from the prediction thread only.
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "flyco/platform/clock.hpp"
#include "flyco/platform/log.hpp"
#include "flyco/prediction/prediction_link.hpp"
#include "flyco/prediction/wire_codec.hpp"
#include "request_responder.hpp"

namespace flyco::sim_app {

class SimGroundLink final : public prediction::PredictionLink {
 public:
  // compute_model: the ground predictor's time per answer; zero: as measured here.
  SimGroundLink(const platform::Clock& clock, prediction::Predictor& ground_predictor,
                platform::Nanos round_trip = std::chrono::milliseconds(300), platform::Nanos compute_model = platform::Nanos{0})
      : clock_(clock), responder_(ground_predictor), round_trip_(round_trip), compute_model_(compute_model) {}

  // Before the run: the link is down from `from` to `to` (stack clock).
  void add_outage(platform::Nanos from, platform::Nanos to) { outages_.emplace_back(from, to); }
  // Before the run: every request sent is also written, as its wire bytes, to
  // `dir`/request-<id>.req (an existing folder), for replaying offline (bench_prediction
  // --replay). A failed write is logged and ends the recording; the flight goes on.
  void record_requests(std::filesystem::path dir) { record_dir_ = std::move(dir); }

  platform::Status send_request(std::span<const std::uint8_t> message) override {
    if (!record_dir_.empty()) record(message);
    const platform::Nanos now = clock_.now();
    if (down_at(now)) {
      ++lost_;
      return platform::Status::ok();  // sent into a dead link: nothing comes back
    }
    Answer a;
    if (!responder_.answer(message, ++packets_, a.bytes)) return platform::Status::ok();
    const auto compute = compute_model_ > platform::Nanos{0}
                             ? compute_model_
                             : std::chrono::duration_cast<platform::Nanos>(
                                   std::chrono::duration<double, std::milli>(responder_.stats().last_compute_ms));
    a.due = now + round_trip_ + compute;
    answers_.push_back(std::move(a));
    return platform::Status::ok();
  }

  // Never waits: in lockstep the clock moves only when every thread is idle.
  bool receive_response(std::vector<std::uint8_t>& out, std::chrono::milliseconds) override {
    const platform::Nanos now = clock_.now();
    while (!answers_.empty() && answers_.front().due <= now) {
      Answer a = std::move(answers_.front());
      answers_.pop_front();
      if (down_at(a.due)) {
        ++lost_;
        continue;
      }
      out = std::move(a.bytes);
      return true;
    }
    return false;
  }

  const ground::ResponderStats& ground_stats() const { return responder_.stats(); }
  std::uint64_t lost() const { return lost_; }

 private:
  struct Answer {
    platform::Nanos due{0};
    std::vector<std::uint8_t> bytes;
  };
  void record(std::span<const std::uint8_t> message) {
    std::uint64_t id = 0;
    prediction::peek_message(message, id);
    const std::filesystem::path path = record_dir_ / ("request-" + std::to_string(id) + ".req");
    std::ofstream file(path, std::ios::binary);
    file.write(reinterpret_cast<const char*>(message.data()), std::streamsize(message.size()));
    if (!file.good()) {
      FLYCO_LOG_WARN("ground", "recording requests stopped: %s could not be written", path.c_str());
      record_dir_.clear();
    }
  }
  bool down_at(platform::Nanos t) const {
    for (const auto& [from, to] : outages_)
      if (t >= from && t < to) return true;
    return false;
  }

  const platform::Clock& clock_;
  ground::RequestResponder responder_;
  platform::Nanos round_trip_;
  platform::Nanos compute_model_;
  std::vector<std::pair<platform::Nanos, platform::Nanos>> outages_;
  std::deque<Answer> answers_;
  std::filesystem::path record_dir_;
  std::uint64_t packets_ = 0, lost_ = 0;
};

}  // namespace flyco::sim_app
