// SPDX-License-Identifier: Apache-2.0
#pragma once
// The delivered images' cameras and poses in COLMAP's text model (cameras.txt, images.txt,
// points3D.txt), which COLMAP, OpenMVS, Meshroom's importers and most photogrammetry tools
// read as a known-pose reconstruction to triangulate from.
//
// Conventions (COLMAP's, which differ from ours in two places):
//  - images.txt holds the world -> camera rotation as a unit quaternion (QW QX QY QZ, Hamilton)
//    and translation; our poses are camera -> world, so each entry is the inverse. The camera
//    axes are the same (x right, y down, z forward).
//  - COLMAP puts the centre of the top-left pixel at (0.5, 0.5), our intrinsics at (0, 0), so
//    the principal point moves by half a pixel on the way out and back on the way in.
// The writer is used incrementally (one image entry at a time, as the recorder keeps them), so
// a mission that ends abruptly still leaves a readable model of what it captured.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "flyco/hal/camera.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::delivery {

struct ColmapImage {
  std::uint32_t id = 0;  // >= 1
  std::uint32_t camera_id = 1;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  std::string name;  // relative to the images folder, no whitespace
};

struct ColmapModel {
  hal::CameraIntrinsics camera;  // our pixel convention
  std::vector<ColmapImage> images;
};

// File contents, each complete with COLMAP's header comments.
std::string colmap_cameras_text(const hal::CameraIntrinsics& camera);
std::string colmap_images_header();
std::string colmap_image_entry(const ColmapImage& image);  // the image line and its (empty) points line
std::string colmap_points_text();                          // no triangulated points: the tools make them

// Reads cameras.txt and images.txt from `dir` (one PINHOLE or SIMPLE_PINHOLE camera). Errors
// name the file, the line and what was wrong; on error `out` is left as it was.
platform::Status read_colmap_model(const std::filesystem::path& dir, ColmapModel& out);

}  // namespace flyco::delivery
