// SPDX-License-Identifier: Apache-2.0
#pragma once
// The image recorder: on the storage thread (low priority, ~5 Hz), takes the segmented frames
// perception published since its last look, keeps those the capture policy wants, and writes
// each as a JPEG with its pose appended to the COLMAP model in the same folder. Everything is
// on storage as soon as it is kept: each image is written under a temporary name and renamed,
// and its images.txt entry is flushed after it, so a flight that ends abruptly still leaves a
// consistent model of every image whose file exists.
//
// Not a real-time loop: encoding a JPEG allocates and takes milliseconds, which is why it runs
// on a thread of its own and never on perception's.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "flyco/delivery/capture_policy.hpp"
#include "flyco/delivery/colmap_model.hpp"
#include "flyco/perception/segmented_frame_buffer.hpp"

namespace flyco::delivery {

struct RecordedImage {
  ColmapImage colmap;
  platform::Nanos t{0};  // exposure time (stack clock)
  double target_share = 0;
};

struct RecorderConfig {
  CaptureConfig capture;
  int jpeg_quality = 92;
};

struct RecorderStats {
  std::uint64_t frames_seen = 0;
  std::uint64_t kept = 0;
  std::uint64_t write_failures = 0;
  std::uint64_t bytes = 0;
};

// The share of a frame's pixels in its target mask (what CapturePolicy::wants weighs).
double mask_share(const cv::Mat1b& mask);

class ImageRecorder {
 public:
  // `dir` receives images/, cameras.txt, images.txt and points3D.txt.
  ImageRecorder(RecorderConfig config, std::filesystem::path dir);
  ~ImageRecorder();
  ImageRecorder(const ImageRecorder&) = delete;
  ImageRecorder& operator=(const ImageRecorder&) = delete;

  // Boot: creates the folder and the model files; an error names the path.
  platform::Status open();
  // Storage thread.
  void step(perception::SegmentedFrameBuffer& frames);
  // Closes the model files; after this, and once the storage thread has stopped, images() is
  // the complete list.
  void close();

  const std::vector<RecordedImage>& images() const { return images_; }
  std::uint64_t kept() const { return kept_.load(std::memory_order_relaxed); }  // any thread
  RecorderStats stats() const;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  bool write_image(const perception::SegmentedFrame& frame, const std::string& name);

  RecorderConfig config_;
  std::filesystem::path dir_;
  CapturePolicy policy_;
  std::FILE* images_txt_ = nullptr;
  bool camera_written_ = false;
  bool have_frame_ = false;
  std::uint64_t last_frame_ = 0;
  std::vector<perception::SegmentedFrame> incoming_;
  std::vector<std::uint8_t> jpeg_;
  std::vector<RecordedImage> images_;
  std::atomic<std::uint64_t> kept_{0};
  RecorderStats stats_;
};

}  // namespace flyco::delivery
