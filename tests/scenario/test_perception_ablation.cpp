// SPDX-License-Identifier: Apache-2.0
// Perception ablation (issue 4): plain projection against cross-modal refinement on the same
// simulated flight. The refinement must keep 3D target precision and recall >= 95% after the
// plain projection has collapsed, with memory flat.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "flyco/perception/cross_modal_refiner.hpp"
#include "perception_ablation_flight.hpp"

namespace flyco::scenario {
namespace {

struct Tally {
  double tp = 0, fp = 0, fn = 0;
  void add(const std::vector<mapping::LabeledPoint>& labeled, const std::vector<std::uint32_t>& truth,
           const perception::CameraView& view, std::uint32_t target) {
    for (std::size_t i = 0; i < labeled.size(); ++i) {
      cv::Point2f px;
      float depth = 0;
      if (!view.project(labeled[i].position, px, depth)) continue;  // judged where the camera looks
      const bool is_target = truth[i] == target;
      const bool said_target = labeled[i].label == mapping::PointLabel::kTarget;
      tp += is_target && said_target;
      fp += !is_target && said_target;
      fn += is_target && !said_target;
    }
  }
  double precision() const { return tp + fp > 0 ? tp / (tp + fp) : 1.0; }
  double recall() const { return tp + fn > 0 ? tp / (tp + fn) : 1.0; }
};

TEST(PerceptionAblation, RefinementHoldsAfterPlainProjectionCollapses) {
  AblationWorld w;
  ASSERT_TRUE(build_ablation_world(w).is_ok());
  AblationFlight flight(w);
  perception::SimSegmenter plain_model(ablation_model(w)), refined_model(ablation_model(w));
  perception::RefinerConfig plain_config;
  plain_config.cross_modal = false;
  perception::CrossModalRefiner plain(plain_model, plain_config);
  perception::CrossModalRefiner refined(refined_model, {});

  AblationFrame f;
  hal::sim::RenderedImage image;
  flight.frame(0, f, image);
  // The user's box: the building's pixels, padded as a person would draw it.
  cv::Mat1b target_pixels;
  cv::compare(AblationFlight::ids_of(image), cv::Scalar(w.target), target_pixels, cv::CMP_EQ);
  cv::Rect box = cv::boundingRect(target_pixels);
  box -= cv::Point(box.width / 10, box.height / 10);
  box += cv::Size(box.width / 5, box.height / 5);
  perception::Prompt prompt{"scan the red-brick building", {cv::Rect2f(box)}, {}};
  perception::PerceptionFrame frame{0, platform::Nanos(0), AblationFlight::bgr_of(image), f.view, f.points};
  plain_model.set_object_ids(AblationFlight::ids_of(image));
  ASSERT_TRUE(plain.start(frame, prompt).is_ok());
  refined_model.set_object_ids(AblationFlight::ids_of(image));
  ASSERT_TRUE(refined.start(frame, prompt).is_ok());

  // Windows of 30 frames: precision and recall of each pipeline, and memory.
  constexpr int kWindow = 30;
  std::vector<Tally> plain_windows(AblationFlight::kFrames / kWindow), refined_windows(plain_windows.size());
  Tally plain_after, refined_after;  // from the end of the look-away on
  std::size_t memory_at_30 = 0;
  perception::PerceptionResult out;
  for (int k = 1; k < AblationFlight::kFrames; ++k) {
    flight.frame(k, f, image);
    frame = {std::uint64_t(k), platform::Nanos(std::int64_t(k) * 100'000'000), AblationFlight::bgr_of(image), f.view, f.points};
    const std::size_t win = std::size_t(k / kWindow);
    plain_model.set_object_ids(AblationFlight::ids_of(image));
    ASSERT_TRUE(plain.process(frame, out).is_ok());
    if (win < plain_windows.size()) plain_windows[win].add(out.labeled, f.point_objects, f.view, w.target);
    if (k >= AblationFlight::kLookAwayEnd + 5) plain_after.add(out.labeled, f.point_objects, f.view, w.target);
    refined_model.set_object_ids(AblationFlight::ids_of(image));
    ASSERT_TRUE(refined.process(frame, out).is_ok());
    if (win < refined_windows.size()) refined_windows[win].add(out.labeled, f.point_objects, f.view, w.target);
    if (k >= AblationFlight::kLookAwayEnd + 5) refined_after.add(out.labeled, f.point_objects, f.view, w.target);
    if (k == 30) memory_at_30 = refined.memory().bytes();
  }
  std::printf("frames      plain P / R        refined P / R\n");
  for (std::size_t i = 0; i < plain_windows.size(); ++i)
    std::printf("%3zu-%3zu   %5.1f%% / %5.1f%%    %5.1f%% / %5.1f%%\n", i * kWindow, (i + 1) * kWindow - 1,
                100 * plain_windows[i].precision(), 100 * plain_windows[i].recall(), 100 * refined_windows[i].precision(),
                100 * refined_windows[i].recall());
  std::printf("after the look-away: plain P %.1f%% R %.1f%%; refined P %.1f%% R %.1f%%\n", 100 * plain_after.precision(),
              100 * plain_after.recall(), 100 * refined_after.precision(), 100 * refined_after.recall());
  std::printf("refined: %llu re-initialisations, memory bank %zu bytes at frame 30 and %zu at the end, %zu cells\n",
              static_cast<unsigned long long>(refined.counters().reinitialisations), memory_at_30, refined.memory().bytes(),
              refined.clusters().stats().cells);

  EXPECT_LT(plain_after.recall(), 0.5) << "the plain projection collapsed after the look-away";
  EXPECT_GE(refined_after.precision(), 0.95);
  EXPECT_GE(refined_after.recall(), 0.95);
  EXPECT_GT(refined.counters().reinitialisations, 0U);
  EXPECT_EQ(refined.memory().bytes(), memory_at_30) << "memory flat once the window filled";
  EXPECT_EQ(plain.counters().rejected_frames + refined.counters().rejected_frames, 0U);
}

}  // namespace
}  // namespace flyco::scenario
