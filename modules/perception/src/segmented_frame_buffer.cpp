// SPDX-License-Identifier: Apache-2.0
#include "flyco/perception/segmented_frame_buffer.hpp"

#include <algorithm>

namespace flyco::perception {

bool SegmentedFrameBuffer::publish(std::uint64_t frame, platform::Nanos t, const cv::Mat3b& image, const cv::Mat1b& mask,
                                   const CameraView& view) {
  // The free slot first, else the oldest ready one; a slot being read is passed over.
  for (int attempt = 0; attempt < 2; ++attempt) {
    Slot* best = nullptr;
    for (Slot& s : slots_) {
      const std::uint32_t st = s.state.load(std::memory_order_acquire);
      if (st == kFree) {
        best = &s;
        break;
      }
      if (st == kReady && (best == nullptr || s.order.load(std::memory_order_relaxed) < best->order.load(std::memory_order_relaxed)))
        best = &s;
    }
    if (best == nullptr) break;
    std::uint32_t expected = best->state.load(std::memory_order_acquire);
    if (expected == kReading || expected == kWriting) continue;
    if (!best->state.compare_exchange_strong(expected, kWriting, std::memory_order_acq_rel)) continue;  // a reader won
    SegmentedFrame& d = best->data;
    d.frame = frame;
    d.t = t;
    image.copyTo(d.image);
    mask.copyTo(d.mask);
    d.view = view;
    best->order.store(published_.fetch_add(1, std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    best->state.store(kReady, std::memory_order_release);
    return true;
  }
  skipped_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void SegmentedFrameBuffer::snapshot(std::vector<SegmentedFrame>& out, std::optional<std::uint64_t> after_frame) {
  out.clear();
  std::vector<std::pair<std::uint64_t, SegmentedFrame>> taken;
  for (Slot& s : slots_) {
    std::uint32_t expected = kReady;
    if (!s.state.compare_exchange_strong(expected, kReading, std::memory_order_acq_rel)) continue;
    if (after_frame && s.data.frame <= *after_frame) {
      s.state.store(kReady, std::memory_order_release);
      continue;
    }
    SegmentedFrame copy;
    copy.frame = s.data.frame;
    copy.t = s.data.t;
    copy.image = s.data.image.clone();
    copy.mask = s.data.mask.clone();
    copy.view = s.data.view;
    taken.emplace_back(s.order.load(std::memory_order_relaxed), std::move(copy));
    s.state.store(kReady, std::memory_order_release);
  }
  std::sort(taken.begin(), taken.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [order, frame] : taken) out.push_back(std::move(frame));
}

}  // namespace flyco::perception
