// SPDX-License-Identifier: Apache-2.0
#include "flyco/perception/cross_modal_refiner.hpp"

#include <opencv2/core.hpp>
#include <string>

#include "flyco/geometry/farthest_point_sampling.hpp"

namespace flyco::perception {

CrossModalRefiner::CrossModalRefiner(Segmenter& segmenter, RefinerConfig config)
    : segmenter_(segmenter),
      config_(config),
      bank_(config.memory_window),
      clusters_(config.clusters),
      tracker_(config.tracker) {}

platform::Status CrossModalRefiner::check(const PerceptionFrame& frame) {
  auto refuse = [&](const std::string& why) {
    ++counters_.rejected_frames;
    std::uint64_t suppressed = 0;
    if (reject_log_.allow(frame.t, suppressed))
      FLYCO_LOG_WARN("perception", "frame %llu refused: %s (%llu refused in all)",
                     static_cast<unsigned long long>(frame.frame), why.c_str(),
                     static_cast<unsigned long long>(counters_.rejected_frames));
    return platform::Status::error("perception: frame " + std::to_string(frame.frame) + ": " + why);
  };
  if (frame.image.empty()) return refuse("empty image");
  if (!frame.view.valid()) return refuse("camera pose or intrinsics not valid (non-finite or zero)");
  if (frame.image.cols != frame.view.intrinsics.width || frame.image.rows != frame.view.intrinsics.height)
    return refuse("image is " + std::to_string(frame.image.cols) + "x" + std::to_string(frame.image.rows) +
                  " but the intrinsics say " + std::to_string(frame.view.intrinsics.width) + "x" +
                  std::to_string(frame.view.intrinsics.height));
  if (started_ && frame.image.size() != image_size_)
    return refuse("image size changed from " + std::to_string(image_size_.width) + "x" +
                  std::to_string(image_size_.height));
  // Points: only finite ones go on (copied into a buffer kept between frames).
  finite_points_.clear();
  for (const Eigen::Vector3f& p : frame.points) {
    if (p.allFinite()) {
      finite_points_.push_back(p);
    } else {
      ++counters_.rejected_points;
    }
  }
  return platform::Status::ok();
}

platform::Status CrossModalRefiner::run_segmenter(const PerceptionFrame& frame, const Prompt* prompt,
                                                  std::span<const MemoryEntry* const> keyframes, Segmentation& out) {
  SegmentRequest request;
  request.frame = frame.frame;
  request.image = frame.image;
  request.view = frame.view;
  request.prompt = prompt;
  request.keyframes = keyframes;
  platform::Status s = segmenter_.segment(request, out);
  if (!s) {
    ++counters_.segmenter_errors;
    return s;
  }
  if (out.mask.size() != frame.image.size()) {
    ++counters_.segmenter_errors;
    return platform::Status::error(std::string("perception: ") + segmenter_.name() + " returned a mask of the wrong size");
  }
  return s;
}

platform::Status CrossModalRefiner::start(const PerceptionFrame& first, const Prompt& prompt) {
  if (platform::Status s = check(first); !s) return s;
  if (!prompt.has_visual()) return platform::Status::error("perception: the first prompt needs a box or a click");
  text_prompt_ = Prompt{prompt.text, {}, {}};
  virtual_prompt_ = Prompt{prompt.text, {}, {}};
  virtual_prompt_.points.reserve(config_.virtual_prompts);
  if (platform::Status s = run_segmenter(first, &prompt, {}, current_); !s) return s;
  if (cv::countNonZero(current_.mask) == 0)
    return platform::Status::error("perception: the prompt selects nothing in the first frame");
  image_size_ = first.image.size();
  tracker_.reset(mask_box(current_.mask));
  clusters_.initialise(finite_points_, first.view, current_.mask);
  bank_.push(first.frame, current_, first.view, 1.0F, 1.0F);  // the user's own prompt: fully trusted
  started_ = true;
  return platform::Status::ok();
}

platform::Status CrossModalRefiner::process(const PerceptionFrame& frame, PerceptionResult& out) {
  if (!started_) return platform::Status::error("perception: process() before start()");
  if (platform::Status s = check(frame); !s) return s;
  ++counters_.frames;
  out.reinitialised = false;
  out.box_iou = -1;
  out.s_geo = 0;
  const KeyframePolicy policy = config_.cross_modal ? KeyframePolicy::kScored : KeyframePolicy::kMostRecent;
  const auto keyframes = bank_.select(config_.keyframes, policy);
  if (platform::Status s = run_segmenter(frame, &text_prompt_, keyframes, current_); !s) return s;

  if (config_.cross_modal) {
    clusters_.visible_targets(frame.view, target_centres_, out.projected, covered_);
    if (!target_centres_.empty()) {
      cv::bitwise_and(current_.mask, covered_, checked_mask_);
      out.box_iou = box_iou(mask_box(checked_mask_), mask_box(out.projected));
      if (out.box_iou < config_.reinit_iou) {
        // Re-initialisation: virtual point prompts from the target cells, the original text.
        geometry::farthest_point_sample(target_centres_, config_.virtual_prompts, samples_, fps_scratch_);
        virtual_prompt_.points.clear();
        for (std::size_t i : samples_) {
          cv::Point2f px;
          float depth = 0;
          if (frame.view.project(target_centres_[i], px, depth)) virtual_prompt_.points.push_back({px, true});
        }
        if (!virtual_prompt_.points.empty()) {
          if (platform::Status s = run_segmenter(frame, &virtual_prompt_, {}, current_); !s) return s;
          tracker_.reset(mask_box(current_.mask));
          clusters_.relabel_visible(frame.view, current_.mask);
          out.reinitialised = true;
          ++counters_.reinitialisations;
        }
      }
    }
    cv::bitwise_and(current_.mask, covered_, checked_mask_);
    out.s_geo = float(pixel_iou(out.projected, checked_mask_));
  } else {
    out.projected.release();
  }
  // Temporal consistency (Eq. 3): the predicted box against this mask's box.
  const cv::Rect box = mask_box(current_.mask);
  if (out.reinitialised) {
    out.s_kf = 1.0F;  // the filter restarted on this very box
  } else {
    out.s_kf = tracker_.initialised() ? float(box_iou(tracker_.predict(), box)) : 0.0F;
    tracker_.update(box);
  }
  if (box.empty()) ++counters_.empty_masks;
  bank_.push(frame.frame, current_, frame.view, out.s_kf, out.s_geo);
  current_.mask.copyTo(out.mask);
  out.score = current_.score;
  if (config_.cross_modal) {
    const bool trusted = out.reinitialised || out.box_iou >= config_.label_new_cells_iou;
    clusters_.add(finite_points_, frame.view, trusted ? current_.mask : cv::Mat1b());
  }
  label_points(frame, current_.mask, out.labeled);
  return platform::Status::ok();
}

void CrossModalRefiner::label_points(const PerceptionFrame& frame, const cv::Mat1b& mask,
                                     std::vector<mapping::LabeledPoint>& out) {
  out.clear();
  const CameraView::Projector projector = frame.view.projector();
  for (const Eigen::Vector3f& p : finite_points_) {
    mapping::PointLabel label = mapping::PointLabel::kUnlabeled;
    if (config_.cross_modal) {
      switch (clusters_.label_at(p)) {
        case CellLabel::kTarget:
          label = mapping::PointLabel::kTarget;
          break;
        case CellLabel::kOther:
        case CellLabel::kGround:
          label = mapping::PointLabel::kNonTarget;
          break;
        case CellLabel::kUnknown:
          break;
      }
    } else {
      cv::Point2f px;
      float depth = 0;
      if (projector.project(p, px, depth))
        label = mask(int(px.y), int(px.x)) != 0 ? mapping::PointLabel::kTarget : mapping::PointLabel::kNonTarget;
    }
    out.push_back({p, label});
  }
}

}  // namespace flyco::perception
