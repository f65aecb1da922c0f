// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulator's stand-in for the segmentation foundation model. It answers from the rendered
// object-id image, and fails the way a streaming SAM2 does, each failure switchable and seeded:
//  - boundary noise: pixels near the mask's edge flip at random;
//  - leakage: the mask spreads into touching objects that look like the target (same colour and
//    material), further every frame that its memory carried the leak on;
//  - drift: the mask slides off the object, a little more every frame tracked from memory;
//  - collapse: an empty mask once the keyframes it is given all lack the target, or after a
//    large viewpoint change from every keyframe (stale memory); it stays empty until prompted.
// Errors live in the memory features, so the keyframes it is handed decide how much error the
// next frame inherits: good keyframe selection slows the decay, and a point or box prompt
// starts over clean (the object under the prompt).
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "flyco/perception/segmenter.hpp"

namespace flyco::perception {

struct SimSegmenterConfig {
  std::uint64_t seed = 1;
  std::vector<std::uint16_t> ignore_ids{0};  // never chosen as the object (sky, ground)
  bool boundary_noise = true;
  int boundary_px = 2;
  double boundary_flip = 0.3;
  bool leakage = true;
  std::vector<std::uint16_t> look_alike_ids;  // objects the target can leak into
  double leak_per_frame = 0.02;               // growth of the leak, in units of leak_extent_px
  double leak_extent_px = 120;
  bool drift = true;
  double drift_px_per_frame = 0.4;
  bool collapse = true;
  double collapse_view_change_deg = 35;
};

class SimSegmenter final : public Segmenter {
 public:
  explicit SimSegmenter(SimSegmenterConfig config);

  // The simulator's object ids for the frame about to be segmented (the image's size).
  void set_object_ids(const cv::Mat_<std::uint16_t>& ids) { ids_ = ids; }

  platform::Status segment(const SegmentRequest& request, Segmentation& out) override;
  const char* name() const override { return "simulated foundation model"; }

 private:
  // What the memory features hold for one frame.
  struct State {
    float object = 0;  // id tracked (0: lost)
    float leak = 0;    // in units of leak_extent_px
    float drift_x = 0, drift_y = 0;  // px
  };
  static State state_of(const MemoryEntry& e);
  static void store(const State& s, cv::Mat& features);
  std::uint16_t object_under(const Prompt& prompt) const;

  SimSegmenterConfig config_;
  cv::Mat_<std::uint16_t> ids_;
  cv::Mat1b object_, look_alike_, band_, noise_, scratch_;
  cv::Mat1f distance_;
};

}  // namespace flyco::perception
