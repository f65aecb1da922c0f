// SPDX-License-Identifier: Apache-2.0
#include "flyco/perception/sim_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

namespace flyco::perception {

SimSegmenter::SimSegmenter(SimSegmenterConfig config) : config_(std::move(config)) {}

SimSegmenter::State SimSegmenter::state_of(const MemoryEntry& e) {
  State s;
  if (e.features.total() >= 4 && e.features.type() == CV_32F) {
    const float* f = e.features.ptr<float>();
    s = {f[0], f[1], f[2], f[3]};
  }
  return s;
}

void SimSegmenter::store(const State& s, cv::Mat& features) {
  features.create(1, 4, CV_32F);
  float* f = features.ptr<float>();
  f[0] = s.object;
  f[1] = s.leak;
  f[2] = s.drift_x;
  f[3] = s.drift_y;
}

// The object a visual prompt points at: the majority id under the positive points, else the
// id covering most of the first box.
std::uint16_t SimSegmenter::object_under(const Prompt& prompt) const {
  std::map<std::uint16_t, int> votes;
  auto ignored = [&](std::uint16_t id) {
    return std::find(config_.ignore_ids.begin(), config_.ignore_ids.end(), id) != config_.ignore_ids.end();
  };
  for (const PointPrompt& p : prompt.points) {
    const int u = int(p.pixel.x), v = int(p.pixel.y);
    if (!p.positive || u < 0 || v < 0 || u >= ids_.cols || v >= ids_.rows) continue;
    if (!ignored(ids_(v, u))) ++votes[ids_(v, u)];
  }
  if (votes.empty() && !prompt.boxes.empty()) {
    const cv::Rect box = cv::Rect(prompt.boxes.front()) & cv::Rect(0, 0, ids_.cols, ids_.rows);
    for (int v = box.y; v < box.y + box.height; ++v)
      for (int u = box.x; u < box.x + box.width; ++u)
        if (!ignored(ids_(v, u))) ++votes[ids_(v, u)];
  }
  std::uint16_t best = 0;
  int most = 0;
  for (const auto& [id, n] : votes)
    if (n > most) {
      best = id;
      most = n;
    }
  return best;
}

platform::Status SimSegmenter::segment(const SegmentRequest& request, Segmentation& out) {
  if (ids_.empty() || ids_.size() != request.image.size())
    return platform::Status::error("sim segmenter: no object-id image of the frame's size");
  State state;
  const bool prompted = request.prompt != nullptr && request.prompt->has_visual();
  if (prompted) {
    state.object = float(object_under(*request.prompt));
  } else {
    // Track from memory: the keyframes' majority object, their mean error, plus this frame's.
    std::map<int, int> votes;
    double leak = 0, dx = 0, dy = 0;
    int n = 0;
    double nearest_view_deg = 180;
    for (const MemoryEntry* k : request.keyframes) {
      const State s = state_of(*k);
      const bool has_target = s.object != 0 && !k->box.empty();
      if (!has_target) continue;
      ++votes[int(s.object)];
      leak += s.leak;
      dx += s.drift_x;
      dy += s.drift_y;
      ++n;
      const double c = std::clamp(k->view.axis().dot(request.view.axis()), -1.0, 1.0);
      nearest_view_deg = std::min(nearest_view_deg, std::acos(c) * 180.0 / M_PI);
    }
    if (n > 0) {
      state.object = float(std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
                             return a.second < b.second;
                           })->first);
      state.leak = float(leak / n + (config_.leakage ? config_.leak_per_frame : 0.0));
      state.drift_x = float(dx / n);
      state.drift_y = float(dy / n);
      if (config_.drift) {
        // A direction fixed per seed: the drift is slow and steady, as a tracker's bias is.
        const double a = double(config_.seed % 360) * M_PI / 180.0;
        state.drift_x += float(config_.drift_px_per_frame * std::cos(a));
        state.drift_y += float(config_.drift_px_per_frame * std::sin(a));
      }
    }
    const bool stale = config_.collapse && (n == 0 || nearest_view_deg > config_.collapse_view_change_deg);
    if (stale) state = {};
  }
  out.mask.create(ids_.size());
  out.mask.setTo(0);
  if (state.object != 0) {
    cv::compare(ids_, cv::Scalar(state.object), object_, cv::CMP_EQ);
    object_.copyTo(out.mask);
    if (config_.leakage && state.leak > 0 && !config_.look_alike_ids.empty()) {
      // Look-alike pixels within the leak's reach of the object spread into the mask.
      cv::bitwise_not(object_, scratch_);
      cv::distanceTransform(scratch_, distance_, cv::DIST_L2, 3);
      cv::compare(distance_, cv::Scalar(state.leak * config_.leak_extent_px), scratch_, cv::CMP_LE);  // in reach
      for (std::uint16_t id : config_.look_alike_ids) {
        cv::compare(ids_, cv::Scalar(id), look_alike_, cv::CMP_EQ);
        cv::bitwise_and(look_alike_, scratch_, look_alike_);
        out.mask.setTo(255, look_alike_);
      }
    }
    if (config_.drift && (state.drift_x != 0 || state.drift_y != 0)) {
      const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, state.drift_x, 0, 1, state.drift_y);
      cv::Mat1b moved;
      cv::warpAffine(out.mask, moved, shift, out.mask.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
      out.mask = moved;
    }
    if (config_.boundary_noise && config_.boundary_px > 0) {
      const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * config_.boundary_px + 1, 2 * config_.boundary_px + 1));
      cv::morphologyEx(out.mask, band_, cv::MORPH_GRADIENT, kernel);
      cv::RNG rng(config_.seed * 1000003ULL + request.frame);
      noise_.create(out.mask.size());
      rng.fill(noise_, cv::RNG::UNIFORM, 0, 256);
      cv::compare(noise_, cv::Scalar(config_.boundary_flip * 256), scratch_, cv::CMP_LT);
      cv::bitwise_and(band_, scratch_, scratch_);
      cv::bitwise_xor(out.mask, scratch_, out.mask);
    }
  }
  // An object out of view keeps its identity in memory; its empty box tells it was not seen.
  const bool empty = cv::countNonZero(out.mask) == 0;
  store(state, out.features);
  out.score = empty ? 0.0F : float(std::clamp(0.95 - 0.3 * state.leak, 0.05, 0.99));
  return platform::Status::ok();
}

}  // namespace flyco::perception
