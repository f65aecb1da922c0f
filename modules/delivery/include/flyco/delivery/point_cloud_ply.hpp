// SPDX-License-Identifier: Apache-2.0
#pragma once
// The target's point cloud as a binary little-endian PLY (x, y, z as float, plus one float
// property per point, e.g. the voxel's target share), which CloudCompare, MeshLab, Open3D and
// PCL read. Written by hand rather than through PCL's io: the format is a ten-line header and
// a packed array, and PCL's io module would pull VTK into the onboard image for it.
#include <filesystem>
#include <span>
#include <string>

#include <Eigen/Core>

#include "flyco/platform/status.hpp"

namespace flyco::delivery {

// `values` is empty or one per point, written as the float property `value_name`. The file is
// written under a temporary name and renamed, so a failure never leaves half a cloud.
platform::Status write_point_cloud_ply(const std::filesystem::path& path, std::span<const Eigen::Vector3f> points,
                                       std::span<const float> values = {}, const std::string& value_name = "value");

}  // namespace flyco::delivery
