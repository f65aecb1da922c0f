// SPDX-License-Identifier: Apache-2.0
#include "flyco/delivery/colmap_model.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace flyco::delivery {
namespace {

constexpr double kColmapPixelOffset = 0.5;  // COLMAP's pixel centres sit at +0.5

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

platform::Status line_error(const std::filesystem::path& file, int line, const std::string& what) {
  return platform::Status::error(file.string() + ":" + std::to_string(line) + ": " + what);
}

// Non-comment lines with their numbers; COLMAP's files start comments with '#'.
struct NumberedLine {
  int number;
  std::string text;
};

platform::Status read_lines(const std::filesystem::path& file, std::vector<NumberedLine>& out) {
  std::ifstream in(file);
  if (!in) return platform::Status::error("cannot read " + file.string());
  std::string text;
  for (int n = 1; std::getline(in, text); ++n) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (!text.empty() && text.front() == '#') continue;
    out.push_back({n, text});
  }
  return platform::Status::ok();
}

platform::Status parse_camera(const std::filesystem::path& file, hal::CameraIntrinsics& camera) {
  std::vector<NumberedLine> lines;
  if (auto s = read_lines(file, lines); !s) return s;
  int found = 0;
  for (const NumberedLine& l : lines) {
    std::istringstream in(l.text);
    std::uint32_t id = 0;
    std::string model;
    if (!(in >> id)) continue;  // blank
    if (++found > 1) return line_error(file, l.number, "more than one camera (the delivery has one)");
    hal::CameraIntrinsics c;
    if (!(in >> model >> c.width >> c.height)) return line_error(file, l.number, "expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS");
    double f = 0;
    if (model == "PINHOLE") {
      if (!(in >> c.fx >> c.fy >> c.cx >> c.cy)) return line_error(file, l.number, "PINHOLE needs fx fy cx cy");
    } else if (model == "SIMPLE_PINHOLE") {
      if (!(in >> f >> c.cx >> c.cy)) return line_error(file, l.number, "SIMPLE_PINHOLE needs f cx cy");
      c.fx = c.fy = f;
    } else {
      return line_error(file, l.number, "camera model '" + model + "' is not a pinhole (PINHOLE or SIMPLE_PINHOLE)");
    }
    if (c.width <= 0 || c.height <= 0 || !(c.fx > 0) || !(c.fy > 0) || !std::isfinite(c.cx) || !std::isfinite(c.cy))
      return line_error(file, l.number, "camera size or parameters out of range");
    c.cx -= kColmapPixelOffset;
    c.cy -= kColmapPixelOffset;
    camera = c;
  }
  if (found == 0) return platform::Status::error(file.string() + ": no camera");
  return platform::Status::ok();
}

platform::Status parse_images(const std::filesystem::path& file, std::vector<ColmapImage>& images) {
  std::vector<NumberedLine> lines;
  if (auto s = read_lines(file, lines); !s) return s;
  // Entries are two lines: the image, then its 2D points (often empty). A blank line at the
  // very end after the last points line is tolerated.
  while (!lines.empty() && lines.back().text.find_first_not_of(" \t") == std::string::npos && lines.size() % 2 == 1) lines.pop_back();
  for (std::size_t i = 0; i < lines.size(); i += 2) {
    const NumberedLine& l = lines[i];
    std::istringstream in(l.text);
    ColmapImage image;
    double qw, qx, qy, qz, tx, ty, tz;
    if (!(in >> image.id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> image.camera_id >> image.name))
      return line_error(file, l.number, "expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    const Eigen::Quaterniond q(qw, qx, qy, qz);
    const Eigen::Vector3d t(tx, ty, tz);
    if (!q.coeffs().allFinite() || !t.allFinite() || std::abs(q.norm() - 1.0) > 1e-3)
      return line_error(file, l.number, "pose is not finite or the quaternion is not of unit length");
    if (image.id == 0) return line_error(file, l.number, "IMAGE_ID 0 (ids start at 1)");
    Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
    camera_from_world.linear() = q.normalized().toRotationMatrix();
    camera_from_world.translation() = t;
    image.world_from_camera = camera_from_world.inverse();
    images.push_back(std::move(image));
  }
  return platform::Status::ok();
}

}  // namespace

std::string colmap_cameras_text(const hal::CameraIntrinsics& c) {
  return "# Camera list with one line of data per camera:\n"
         "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
         "# Number of cameras: 1\n"
         "1 PINHOLE " + std::to_string(c.width) + " " + std::to_string(c.height) + " " + fixed(c.fx, 6) + " " + fixed(c.fy, 6) + " " +
         fixed(c.cx + kColmapPixelOffset, 6) + " " + fixed(c.cy + kColmapPixelOffset, 6) + "\n";
}

std::string colmap_images_header() {
  return "# Image list with two lines of data per image:\n"
         "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
         "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
         "# Poses from the drone's state estimate; no 2D points (the reconstruction finds them).\n";
}

std::string colmap_image_entry(const ColmapImage& image) {
  const Eigen::Isometry3d camera_from_world = image.world_from_camera.inverse();
  Eigen::Quaterniond q(camera_from_world.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;  // one of the two signs, for stable files
  const Eigen::Vector3d& t = camera_from_world.translation();
  return std::to_string(image.id) + " " + fixed(q.w(), 9) + " " + fixed(q.x(), 9) + " " + fixed(q.y(), 9) + " " + fixed(q.z(), 9) + " " +
         fixed(t.x(), 6) + " " + fixed(t.y(), 6) + " " + fixed(t.z(), 6) + " " + std::to_string(image.camera_id) + " " + image.name + "\n\n";
}

std::string colmap_points_text() {
  return "# 3D point list with one line of data per point:\n"
         "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
         "# Number of points: 0, mean track length: 0\n";
}

platform::Status read_colmap_model(const std::filesystem::path& dir, ColmapModel& out) {
  ColmapModel model;
  if (auto s = parse_camera(dir / "cameras.txt", model.camera); !s) return s;
  if (auto s = parse_images(dir / "images.txt", model.images); !s) return s;
  out = std::move(model);
  return platform::Status::ok();
}

}  // namespace flyco::delivery
