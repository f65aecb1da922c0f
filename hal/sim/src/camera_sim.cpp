// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/sim/camera_sim.hpp"

#include <algorithm>
#include <cmath>

namespace flyco::hal::sim {
namespace {

// Unit vector toward the sun: high in the south-west, so faces seen from the west are lit.
constexpr std::array<float, 3> kSun{-0.4730F, -0.3679F, 0.8005F};
constexpr std::array<std::uint8_t, 3> kSkyBgr{235, 206, 160};

}  // namespace

CameraSim::CameraSim(CameraSimConfig config) : config_(config) {
  intrinsics_.width = config.width;
  intrinsics_.height = config.height;
  intrinsics_.fx = intrinsics_.fy = (config.width / 2.0) / std::tan(config.horizontal_fov_deg * M_PI / 360.0);
  intrinsics_.cx = (config.width - 1) / 2.0;
  intrinsics_.cy = (config.height - 1) / 2.0;
  const std::size_t n = std::size_t(config.width) * std::size_t(config.height);
  rays_.resize(n);
  hits_.resize(n);
  axis_cos_.resize(n);
}

void CameraSim::render(const World& world, const SensorPose& pose, const RenderRequest& what, RenderedImage& out) {
  const int w = config_.width, h = config_.height;
  const auto& r = pose.rotation;
  const std::array<float, 3> origin{float(pose.position.x), float(pose.position.y), float(pose.position.z)};
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double x = (u - intrinsics_.cx) / intrinsics_.fx;
      const double y = (v - intrinsics_.cy) / intrinsics_.fy;
      const double norm = std::sqrt(x * x + y * y + 1.0);
      const double cx = x / norm, cy = y / norm, cz = 1.0 / norm;
      Ray& ray = rays_[std::size_t(v) * w + u];
      ray.origin = origin;
      ray.direction = {float(r[0] * cx + r[1] * cy + r[2] * cz), float(r[3] * cx + r[4] * cy + r[5] * cz),
                       float(r[6] * cx + r[7] * cy + r[8] * cz)};
      ray.t_max = float(config_.max_range);
      axis_cos_[std::size_t(v) * w + u] = float(cz);
    }
  }
  world.cast(rays_, hits_);

  const std::size_t n = rays_.size();
  out.intrinsics = intrinsics_;
  if (what.colour) out.bgr.resize(n * 3);
  if (what.object_ids) out.object_id.resize(n);
  if (what.depth) out.depth.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const RayHit& hit = hits_[i];
    if (what.object_ids) out.object_id[i] = static_cast<std::uint16_t>(hit.object_id);
    if (what.depth) out.depth[i] = hit.object_id ? hit.distance * axis_cos_[i] : 0.0F;
    if (!what.colour) continue;
    std::uint8_t* px = &out.bgr[3 * i];
    const WorldObject* obj = world.object(hit.object_id);
    if (obj == nullptr) {
      px[0] = kSkyBgr[0];
      px[1] = kSkyBgr[1];
      px[2] = kSkyBgr[2];
      continue;
    }
    // Two-sided Lambert: the face seen by the camera is the lit one.
    const auto& d = rays_[i].direction;
    float nx = hit.normal[0], ny = hit.normal[1], nz = hit.normal[2];
    if (nx * d[0] + ny * d[1] + nz * d[2] > 0) {
      nx = -nx;
      ny = -ny;
      nz = -nz;
    }
    const float lambert = std::max(0.0F, nx * kSun[0] + ny * kSun[1] + nz * kSun[2]);
    const float shade = 0.45F + 0.55F * lambert;  // sky light plus sun
    const Rgb& c = obj->mesh.colours[hit.triangle];
    px[0] = static_cast<std::uint8_t>(std::min(255.0F, c[2] * shade));
    px[1] = static_cast<std::uint8_t>(std::min(255.0F, c[1] * shade));
    px[2] = static_cast<std::uint8_t>(std::min(255.0F, c[0] * shade));
  }
}

}  // namespace flyco::hal::sim
