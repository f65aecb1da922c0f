// SPDX-License-Identifier: Apache-2.0
#include "flyco/delivery/image_recorder.hpp"

#include <fstream>
#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "flyco/platform/log.hpp"

namespace flyco::delivery {
namespace {

namespace fs = std::filesystem;

bool write_whole(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.flush();
  return bool(out);
}

std::string image_name(std::uint32_t id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06u.jpg", id);
  return buf;
}

}  // namespace

double mask_share(const cv::Mat1b& mask) {
  return mask.empty() ? 0.0 : double(cv::countNonZero(mask)) / double(mask.total());
}

ImageRecorder::ImageRecorder(RecorderConfig config, fs::path dir)
    : config_(config), dir_(std::move(dir)), policy_(config.capture) {}

ImageRecorder::~ImageRecorder() { close(); }

platform::Status ImageRecorder::open() {
  if (auto s = validate(config_.capture); !s) return s;
  if (config_.jpeg_quality < 1 || config_.jpeg_quality > 100)
    return platform::Status::error("image recorder: jpeg_quality = " + std::to_string(config_.jpeg_quality) + " must be in [1, 100]");
  std::error_code ec;
  fs::create_directories(dir_ / "images", ec);
  if (ec) return platform::Status::error("image recorder: cannot create " + (dir_ / "images").string() + ": " + ec.message());
  if (!write_whole(dir_ / "points3D.txt", colmap_points_text()))
    return platform::Status::error("image recorder: cannot write " + (dir_ / "points3D.txt").string());
  images_txt_ = std::fopen((dir_ / "images.txt").c_str(), "w");
  if (images_txt_ == nullptr) return platform::Status::error("image recorder: cannot write " + (dir_ / "images.txt").string());
  const std::string header = colmap_images_header();
  std::fputs(header.c_str(), images_txt_);
  std::fflush(images_txt_);
  images_.reserve(std::size_t(config_.capture.max_images));
  return platform::Status::ok();
}

void ImageRecorder::close() {
  if (images_txt_ != nullptr) std::fclose(images_txt_);
  images_txt_ = nullptr;
}

void ImageRecorder::step(perception::SegmentedFrameBuffer& frames) {
  if (images_txt_ == nullptr) return;
  frames.snapshot(incoming_, have_frame_ ? std::optional<std::uint64_t>(last_frame_) : std::nullopt);
  for (const perception::SegmentedFrame& f : incoming_) {
    have_frame_ = true;
    last_frame_ = f.frame;
    ++stats_.frames_seen;
    const double share = mask_share(f.mask);
    if (!policy_.wants(f.view.world_from_camera, share)) continue;
    if (!camera_written_) {
      // One camera for the mission: the gimbal camera's intrinsics do not change in flight.
      if (!write_whole(dir_ / "cameras.txt", colmap_cameras_text(f.view.intrinsics))) {
        ++stats_.write_failures;
        FLYCO_LOG_WARN("delivery", "image recorder: cannot write %s", (dir_ / "cameras.txt").c_str());
        continue;
      }
      camera_written_ = true;
    }
    RecordedImage r;
    r.colmap.id = std::uint32_t(images_.size() + 1);
    r.colmap.name = image_name(r.colmap.id);
    r.colmap.world_from_camera = f.view.world_from_camera;
    r.t = f.t;
    r.target_share = share;
    if (!write_image(f, r.colmap.name)) continue;
    const std::string entry = colmap_image_entry(r.colmap);
    if (std::fputs(entry.c_str(), images_txt_) < 0 || std::fflush(images_txt_) != 0) {
      ++stats_.write_failures;
      FLYCO_LOG_WARN("delivery", "image recorder: cannot append to %s", (dir_ / "images.txt").c_str());
      continue;
    }
    policy_.kept(f.view.world_from_camera);
    images_.push_back(std::move(r));
    kept_.store(images_.size(), std::memory_order_relaxed);
  }
}

bool ImageRecorder::write_image(const perception::SegmentedFrame& f, const std::string& name) {
  if (!cv::imencode(".jpg", f.image, jpeg_, {cv::IMWRITE_JPEG_QUALITY, config_.jpeg_quality})) {
    ++stats_.write_failures;
    FLYCO_LOG_WARN("delivery", "image recorder: JPEG encoding failed for frame %llu", static_cast<unsigned long long>(f.frame));
    return false;
  }
  const fs::path final_path = dir_ / "images" / name;
  const fs::path temporary = final_path.string() + ".part";
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  bool ok = file != nullptr && std::fwrite(jpeg_.data(), 1, jpeg_.size(), file) == jpeg_.size();
  if (file != nullptr) ok = (std::fclose(file) == 0) && ok;
  std::error_code ec;
  if (ok) fs::rename(temporary, final_path, ec);
  if (!ok || ec) {
    fs::remove(temporary, ec);
    ++stats_.write_failures;
    FLYCO_LOG_WARN("delivery", "image recorder: cannot write %s", final_path.c_str());
    return false;
  }
  stats_.bytes += jpeg_.size();
  return true;
}

RecorderStats ImageRecorder::stats() const {
  RecorderStats s = stats_;
  s.kept = images_.size();
  return s;
}

}  // namespace flyco::delivery
