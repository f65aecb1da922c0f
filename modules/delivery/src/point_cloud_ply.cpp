// SPDX-License-Identifier: Apache-2.0
#include "flyco/delivery/point_cloud_ply.hpp"

#include <bit>
#include <cstdio>
#include <system_error>
#include <vector>

namespace flyco::delivery {

static_assert(std::endian::native == std::endian::little, "the PLY body is written as the machine's floats: little-endian only");

platform::Status write_point_cloud_ply(const std::filesystem::path& path, std::span<const Eigen::Vector3f> points,
                                       std::span<const float> values, const std::string& value_name) {
  if (!values.empty() && values.size() != points.size())
    return platform::Status::error("PLY " + path.string() + ": " + std::to_string(values.size()) + " values for " +
                                   std::to_string(points.size()) + " points");
  if (value_name.empty() || value_name.find_first_of(" \t\n") != std::string::npos)
    return platform::Status::error("PLY " + path.string() + ": property name '" + value_name + "' is empty or has whitespace");
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment FlyCo target point cloud (world ENU, m)\nelement vertex " +
                       std::to_string(points.size()) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (!values.empty()) header += "property float " + value_name + "\n";
  header += "end_header\n";
  const std::size_t stride = values.empty() ? 3 : 4;
  std::vector<float> body;
  body.reserve(points.size() * stride);
  for (std::size_t i = 0; i < points.size(); ++i) {
    body.insert(body.end(), {points[i].x(), points[i].y(), points[i].z()});
    if (!values.empty()) body.push_back(values[i]);
  }
  const std::filesystem::path temporary = path.string() + ".part";
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file == nullptr) return platform::Status::error("PLY: cannot write " + temporary.string());
  bool ok = std::fwrite(header.data(), 1, header.size(), file) == header.size() &&
            std::fwrite(body.data(), sizeof(float), body.size(), file) == body.size();
  ok = (std::fclose(file) == 0) && ok;
  std::error_code ec;
  if (ok) std::filesystem::rename(temporary, path, ec);
  if (!ok || ec) {
    std::filesystem::remove(temporary, ec);
    return platform::Status::error("PLY: writing " + path.string() + " failed");
  }
  return platform::Status::ok();
}

}  // namespace flyco::delivery
