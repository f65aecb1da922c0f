// SPDX-License-Identifier: Apache-2.0
#pragma once
// Perception in the lockstep loop: each completed LiDAR scan is labeled by cross-modal
// refinement on a camera frame rendered by the simulator at that moment, with the simulated
// foundation model answering from the frame's object ids. The camera's pose comes the way it
// will on the drone: the body pose from the telemetry history and the gimbal angles from the
// gimbal driver's feedback, both at the frame's time (CameraPoseSource). Runs inside the
// mapping stage's label hook, on the mapping thread; lockstep guarantees the simulator is not
// stepping meanwhile.
#include <atomic>

#include <opencv2/core.hpp>

#include "flyco/hal/gimbal.hpp"
#include "flyco/hal/sim/simulator.hpp"
#include "flyco/mapping/scan_assembler.hpp"
#include "flyco/perception/camera_pose_source.hpp"
#include "flyco/perception/cross_modal_refiner.hpp"
#include "flyco/perception/segmented_frame_buffer.hpp"
#include "flyco/perception/sim_segmenter.hpp"
#include "cpu_tally.hpp"

namespace flyco::sim_app {

struct SimPerceptionCounters {
  std::uint64_t frames = 0;
  std::uint64_t no_view = 0;        // no camera pose at the frame's time (reason logged by the source)
  std::uint64_t start_failures = 0;
  std::uint64_t refused = 0;        // frames the refiner refused
};

class SimPerception {
 public:
  SimPerception(hal::sim::Simulator& sim, const hal::Gimbal& gimbal, const mapping::PoseSource& body,
                perception::CameraMount mount, perception::SimSegmenterConfig model, perception::RefinerConfig refiner,
                perception::Prompt prompt)
      : sim_(sim),
        gimbal_(gimbal),
        camera_(body, mount),
        model_(std::move(model)),
        refiner_(model_, refiner),
        prompt_(std::move(prompt)) {}

  // Labels `scan`'s points (world) from the camera frame of time `now`.
  void label(mapping::DeskewedScan& scan, platform::Nanos now) {
    const hal::GimbalAttitude g = gimbal_.attitude();
    if (g.valid && g.t_sample != last_gimbal_) {
      last_gimbal_ = g.t_sample;
      camera_.add_gimbal(g);
    }
    perception::CameraView view;
    if (const mapping::PoseLookup r = camera_.view_at(now, sim_.camera_intrinsics(), view); r != mapping::PoseLookup::kOk) {
      ++counters_.no_view;
      last_no_view_ = r;
      return;
    }
    render_cpu_.time([&] { sim_.render({.colour = true, .object_ids = true, .depth = false}, image_); });
    camera_frames_.fetch_add(1, std::memory_order_relaxed);
    refine_cpu_.time([&] { refine(scan, now, view); });
  }

  const perception::CrossModalRefiner& refiner() const { return refiner_; }
  perception::SegmentedFrameBuffer& frames() { return frames_; }
  const SimPerceptionCounters& counters() const { return counters_; }
  // CPU time on the mapping thread: the simulator rendering each frame, which the real camera
  // does not cost the onboard computer, and the refinement after it (with the simulated
  // segmenter, where the real one runs on the GPU).
  const CpuTally& render_cpu() const { return render_cpu_; }
  const CpuTally& refine_cpu() const { return refine_cpu_; }
  std::uint64_t camera_frames() const { return camera_frames_.load(std::memory_order_relaxed); }  // any thread
  mapping::PoseLookup last_no_view() const { return last_no_view_; }

 private:
  // The rendered frame through the cross-modal refiner: `scan`'s points get its labels.
  void refine(mapping::DeskewedScan& scan, platform::Nanos now, const perception::CameraView& view) {
    const cv::Mat3b bgr(image_.intrinsics.height, image_.intrinsics.width, reinterpret_cast<cv::Vec3b*>(image_.bgr.data()));
    model_.set_object_ids(cv::Mat_<std::uint16_t>(image_.intrinsics.height, image_.intrinsics.width, image_.object_id.data()));
    points_.clear();
    for (const mapping::LabeledPoint& p : scan.points) points_.push_back(p.position);
    const perception::PerceptionFrame frame{counters_.frames++, now, bgr, view, points_};
    if (!refiner_.started()) {
      if (!refiner_.start(frame, prompt_)) ++counters_.start_failures;
      return;
    }
    if (!refiner_.process(frame, result_)) {
      ++counters_.refused;
      return;
    }
    // The refiner keeps the scan's (all finite) points in order.
    for (std::size_t i = 0; i < scan.points.size() && i < result_.labeled.size(); ++i) scan.points[i].label = result_.labeled[i].label;
    frames_.publish(frame.frame, now, bgr, result_.mask, view);
  }

  hal::sim::Simulator& sim_;
  const hal::Gimbal& gimbal_;
  perception::CameraPoseSource camera_;
  perception::SimSegmenter model_;
  perception::CrossModalRefiner refiner_;
  perception::Prompt prompt_;
  perception::SegmentedFrameBuffer frames_;
  hal::sim::RenderedImage image_;
  std::vector<Eigen::Vector3f> points_;
  perception::PerceptionResult result_;
  platform::Nanos last_gimbal_{-1};
  SimPerceptionCounters counters_;
  std::atomic<std::uint64_t> camera_frames_{0};  // frames rendered (received), target or not
  CpuTally render_cpu_, refine_cpu_;
  mapping::PoseLookup last_no_view_ = mapping::PoseLookup::kOk;
};

}  // namespace flyco::sim_app
