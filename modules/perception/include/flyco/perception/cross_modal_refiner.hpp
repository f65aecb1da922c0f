// SPDX-License-Identifier: Apache-2.0
#pragma once
// Prompt-grounded perception, frame by frame (paper, "Prompt-grounded Scene Perception",
// Algorithm 1): the segmenter tracks the target from the memory bank's keyframes; the LiDAR
// branch keeps the target's 3D cells; each frame the mask's box is compared with the projected
// target cells' box, and below kappa_reinit the segmenter is re-queried with virtual point
// prompts farthest-point-sampled from the target cells, the box filter restarts and the cells
// the frame sees are relabeled from the corrected mask. Keyframes are the top W_s by
// s_kf + s_geo.
//
// Both comparisons (the box IoU and s_geo) look only at the pixels where the LiDAR has any
// geometry: the Mid-360 sees from -7 to 52 degrees of elevation, so from a few metres up the
// lower part of a building may have no points yet, and a mask there can be neither confirmed
// nor refuted.
//
// With `cross_modal = false` the same class is the baseline the paper ablates against: the
// W_s most recent keyframes, no consistency check, and labels by projecting the mask onto the
// points.
//
// One deviation from Algorithm 1's order, for the labels' sake: the frame's new LiDAR points are
// clustered after the mask is final (so new cells can be labeled from the corrected mask), and
// the target cells the check projects are those known before this frame.
//
// Time alignment is the caller's: `view` must be the camera pose at the image's exposure time
// and `points` the deskewed points measured since the previous frame.
#include <cstdint>
#include <span>
#include <vector>

#include "flyco/mapping/occupancy_map.hpp"
#include "flyco/perception/box_tracker.hpp"
#include "flyco/perception/geometric_clusters.hpp"
#include "flyco/perception/memory_bank.hpp"
#include "flyco/perception/segmenter.hpp"
#include "flyco/platform/log.hpp"

namespace flyco::perception {

struct RefinerConfig {
  std::size_t memory_window = 30;  // W_m
  std::size_t keyframes = 7;       // W_s
  double reinit_iou = 0.7;         // kappa_reinit
  std::size_t virtual_prompts = 8;
  // New LiDAR cells far from every labeled cell take their label from the mask only when the
  // mask agrees with the 3D target at least this well (or was just re-initialised): a mask
  // that leaks a little still passes kappa_reinit, and would hand the leak to the 3D target.
  double label_new_cells_iou = 0.85;
  bool cross_modal = true;         // false: the plain-projection baseline
  ClusterConfig clusters;
  BoxTrackerConfig tracker;
};

struct PerceptionFrame {
  std::uint64_t frame = 0;
  platform::Nanos t{0};  // the image's exposure time (stack clock); also paces the log
  cv::Mat3b image;
  CameraView view;
  std::span<const Eigen::Vector3f> points;  // world, deskewed, since the previous frame
};

struct PerceptionResult {
  cv::Mat1b mask;                               // M_t
  cv::Mat1b projected;                          // M_proj (cross-modal only)
  std::vector<mapping::LabeledPoint> labeled;   // this frame's points with labels
  float score = 0;
  double box_iou = -1;   // mask vs projected target; -1 when the target cells are not in view
  float s_kf = 0, s_geo = 0;
  bool reinitialised = false;
};

struct RefinerCounters {
  std::uint64_t frames = 0;
  std::uint64_t reinitialisations = 0;
  std::uint64_t empty_masks = 0;
  std::uint64_t rejected_frames = 0;   // wrong image size, invalid camera pose
  std::uint64_t rejected_points = 0;   // non-finite
  std::uint64_t segmenter_errors = 0;
};

class CrossModalRefiner {
 public:
  CrossModalRefiner(Segmenter& segmenter, RefinerConfig config = {});

  // The first frame, the user's prompt (text plus a box or clicks) and the first LiDAR data.
  platform::Status start(const PerceptionFrame& first, const Prompt& prompt);
  // Every later frame. A bad frame is refused with a reason, counted and logged (at most once a
  // second); the state is kept, and the next good frame goes on from it.
  platform::Status process(const PerceptionFrame& frame, PerceptionResult& out);

  bool started() const { return started_; }
  const MemoryBank& memory() const { return bank_; }
  const GeometricClusters& clusters() const { return clusters_; }
  const RefinerCounters& counters() const { return counters_; }

 private:
  platform::Status check(const PerceptionFrame& frame);
  platform::Status run_segmenter(const PerceptionFrame& frame, const Prompt* prompt,
                                 std::span<const MemoryEntry* const> keyframes, Segmentation& out);
  void label_points(const PerceptionFrame& frame, const cv::Mat1b& mask, std::vector<mapping::LabeledPoint>& out);

  Segmenter& segmenter_;
  RefinerConfig config_;
  MemoryBank bank_;
  GeometricClusters clusters_;
  BoxTracker tracker_;
  // The user's text alone (tracking), and with the virtual point prompts (re-initialisation):
  // built at start so a frame does not allocate them.
  Prompt text_prompt_, virtual_prompt_;
  cv::Size image_size_;
  bool started_ = false;
  RefinerCounters counters_;
  Segmentation current_;
  std::vector<Eigen::Vector3f> target_centres_;
  std::vector<std::size_t> samples_;
  std::vector<float> fps_scratch_;
  std::vector<Eigen::Vector3f> finite_points_;
  cv::Mat1b covered_, checked_mask_;
  platform::LogThrottle reject_log_{std::chrono::seconds(1)};
};

}  // namespace flyco::perception
