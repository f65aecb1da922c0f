# SPDX-License-Identifier: Apache-2.0
# delivery: what the mission hands over after landing. Onboard, during the flight: the capture
# policy and the image recorder (keyframes of the target with their camera poses, written as
# JPEG on the storage thread). At the end: the COLMAP text model of those images and the
# target's point cloud as PLY. The reader of the COLMAP model is here too, so evaluations and
# tests read the delivery the way a photogrammetry tool would.
if(TARGET flyco_perception AND TARGET flyco::opencv_imgcodecs)
  flyco_library(delivery
    SOURCES
      src/capture_policy.cpp
      src/image_recorder.cpp
      src/colmap_model.cpp
      src/point_cloud_ply.cpp
    DEPS flyco::perception flyco::platform Eigen3::Eigen
    PRIVATE_DEPS flyco::opencv_imgcodecs flyco::opencv_core)
elseif(NOT CMAKE_CROSSCOMPILING)
  message(WARNING "perception or OpenCV imgcodecs not built: modules/delivery is not built")
endif()
