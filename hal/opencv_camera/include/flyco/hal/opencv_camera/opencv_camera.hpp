// SPDX-License-Identifier: Apache-2.0
#pragma once
// Camera through OpenCV's VideoCapture: a V4L2 device ("/dev/video0"), a GStreamer pipeline
// (any source containing " ! ", e.g. "nvarguscamerasrc ! nvvidconv ! video/x-raw,format=BGRx !
// videoconvert ! appsink" on the Jetson), an image sequence ("frames/%04d.jpg") or a video file
// (through FFmpeg) for replay. Frames are stamped on the stack clock the moment capture returns them. Intrinsics come
// from configuration (the camera's calibration), not from the device.
#include <memory>
#include <string>

#include "flyco/hal/camera.hpp"

namespace flyco::hal::opencv_camera {

struct OpenCvCameraConfig {
  std::string source = "/dev/video0";
  int width = 0, height = 0;  // requested capture size; 0 keeps the device's
  double fps = 0;             // requested rate; 0 keeps the device's
  CameraIntrinsics intrinsics;  // at the captured size; width/height 0 = use the frame's size
};

class OpenCvCamera final : public Camera {
 public:
  OpenCvCamera(platform::Clock& clock, OpenCvCameraConfig config);
  ~OpenCvCamera() override;

  platform::Status open() override;
  void close() override;
  // Blocks for the next frame; `timeout` bounds the wait where the back end supports read
  // timeouts (V4L2 and GStreamer read as fast as the camera delivers).
  bool grab(CameraFrame& frame, platform::Nanos timeout) override;
  CameraIntrinsics intrinsics() const override { return intrinsics_; }

 private:
  struct Capture;
  platform::Clock& clock_;
  OpenCvCameraConfig config_;
  std::unique_ptr<Capture> capture_;
  CameraIntrinsics intrinsics_;
  std::uint64_t sequence_ = 0;
};

}  // namespace flyco::hal::opencv_camera
