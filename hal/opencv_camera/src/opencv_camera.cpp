// SPDX-License-Identifier: Apache-2.0
// The only translation unit that includes OpenCV's videoio.
#include "flyco/hal/opencv_camera/opencv_camera.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cstring>

namespace flyco::hal::opencv_camera {

struct OpenCvCamera::Capture {
  cv::VideoCapture capture;
  cv::Mat frame;
  cv::Mat bgr;
};

OpenCvCamera::OpenCvCamera(platform::Clock& clock, OpenCvCameraConfig config)
    : clock_(clock), config_(std::move(config)), capture_(std::make_unique<Capture>()) {}

OpenCvCamera::~OpenCvCamera() { close(); }

platform::Status OpenCvCamera::open() {
  // Name the back end rather than let OpenCV probe them all: probing is slow, and some probes
  // (USB cameras through libusb, GStreamer plugins) leave allocations behind.
  int api = cv::CAP_FFMPEG;  // a video file
  if (config_.source.find(" ! ") != std::string::npos) {
    api = cv::CAP_GSTREAMER;
  } else if (config_.source.rfind("/dev/video", 0) == 0) {
    api = cv::CAP_V4L2;
  } else if (config_.source.find('%') != std::string::npos) {
    api = cv::CAP_IMAGES;  // an image sequence such as frames/%04d.png
  }
  bool opened = false;
  try {
    opened = capture_->capture.open(config_.source, api);
    if (opened && config_.width > 0) capture_->capture.set(cv::CAP_PROP_FRAME_WIDTH, config_.width);
    if (opened && config_.height > 0) capture_->capture.set(cv::CAP_PROP_FRAME_HEIGHT, config_.height);
    if (opened && config_.fps > 0) capture_->capture.set(cv::CAP_PROP_FPS, config_.fps);
  } catch (const cv::Exception& e) {
    return platform::Status::error("camera '" + config_.source + "': " + e.what());
  }
  if (!opened) {
    return platform::Status::error("camera '" + config_.source + "': cannot open (" +
                                   (api == cv::CAP_GSTREAMER ? "GStreamer pipeline"
                                    : api == cv::CAP_V4L2    ? "V4L2 device"
                                    : api == cv::CAP_IMAGES  ? "image sequence"
                                                             : "video file") +
                                   ")");
  }
  intrinsics_ = config_.intrinsics;
  return platform::Status::ok();
}

void OpenCvCamera::close() {
  if (capture_ && capture_->capture.isOpened()) capture_->capture.release();
}

bool OpenCvCamera::grab(CameraFrame& frame, platform::Nanos timeout) {
  if (!capture_->capture.isOpened()) return false;
  const double timeout_ms = double(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count());
  capture_->capture.set(cv::CAP_PROP_READ_TIMEOUT_MSEC, timeout_ms);  // ignored where unsupported
  if (!capture_->capture.read(capture_->frame) || capture_->frame.empty()) return false;
  const platform::Nanos stamp = clock_.now();
  cv::Mat* bgr = &capture_->frame;
  if (capture_->frame.channels() == 4) {
    cv::cvtColor(capture_->frame, capture_->bgr, cv::COLOR_BGRA2BGR);
    bgr = &capture_->bgr;
  } else if (capture_->frame.channels() == 1) {
    cv::cvtColor(capture_->frame, capture_->bgr, cv::COLOR_GRAY2BGR);
    bgr = &capture_->bgr;
  }
  const std::size_t bytes = bgr->total() * 3;
  frame.bgr.resize(bytes);  // no reallocation once the buffer has the frame's size
  if (bgr->isContinuous()) {
    std::memcpy(frame.bgr.data(), bgr->data, bytes);
  } else {
    for (int r = 0; r < bgr->rows; ++r)
      std::memcpy(frame.bgr.data() + std::size_t(r) * bgr->cols * 3, bgr->ptr(r), std::size_t(bgr->cols) * 3);
  }
  frame.t_sample = stamp;
  frame.sequence = sequence_++;
  frame.intrinsics = intrinsics_;
  if (frame.intrinsics.width == 0) {
    frame.intrinsics.width = bgr->cols;
    frame.intrinsics.height = bgr->rows;
  }
  return true;
}

}  // namespace flyco::hal::opencv_camera
