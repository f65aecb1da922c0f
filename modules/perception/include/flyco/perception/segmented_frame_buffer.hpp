// SPDX-License-Identifier: Apache-2.0
#pragma once
// The shared buffer between perception and prediction (paper: "the cross-refined 2D and 3D
// target regions with raw data are populated into a shared buffer"): the last few segmented
// frames (image, mask, camera view, time). Perception writes at 10 Hz without ever waiting;
// the prediction stage copies frames out at ~1 Hz to choose the one that shows the most target.
//
// Each slot has an atomic state (free, being written, ready, being read). The writer takes the
// oldest slot no reader holds, so a slow reader costs it nothing but that slot; a reader only
// copies a slot it acquired as ready, so it never sees a half-written frame. No locks, and
// after the first frame per slot no allocation on the writer's side (copyTo into same-size
// matrices).
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "flyco/perception/camera_view.hpp"
#include "flyco/platform/clock.hpp"

namespace flyco::perception {

struct SegmentedFrame {
  std::uint64_t frame = 0;
  platform::Nanos t{0};
  cv::Mat3b image;
  cv::Mat1b mask;
  CameraView view;
};

class SegmentedFrameBuffer {
 public:
  static constexpr std::size_t kSlots = 8;

  // Perception thread. False (and counted) only if every slot is being read.
  bool publish(std::uint64_t frame, platform::Nanos t, const cv::Mat3b& image, const cv::Mat1b& mask,
               const CameraView& view);
  // Any other thread: copies of the ready frames, oldest first; with `after_frame`, only those
  // with a later frame number (a reader that polls faster than slots turn over copies each
  // frame once instead of all eight every time).
  void snapshot(std::vector<SegmentedFrame>& out, std::optional<std::uint64_t> after_frame = std::nullopt);

  std::uint64_t published() const { return published_.load(std::memory_order_relaxed); }
  std::uint64_t skipped() const { return skipped_.load(std::memory_order_relaxed); }

 private:
  enum State : std::uint32_t { kFree, kWriting, kReady, kReading };
  struct Slot {
    std::atomic<std::uint32_t> state{kFree};
    std::atomic<std::uint64_t> order{0};  // publication number, for "oldest"
    SegmentedFrame data;
  };
  std::array<Slot, kSlots> slots_;
  std::atomic<std::uint64_t> published_{0}, skipped_{0};
};

}  // namespace flyco::perception
