// SPDX-License-Identifier: Apache-2.0
// The global planner's frustum against the simulated camera it plans for: every point the
// planner counts as in view projects inside the real image, a margin from its edges, and the
// frustum still spans most of the image (it is not merely shrunk to nothing).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "planner_camera.hpp"

namespace flyco::sim_app {
namespace {

// Pixel of `p` in the simulated camera at `vp` (optical frame x right, y down, z forward, as
// hal::sim::Simulator::camera_pose builds it); false behind the camera.
bool project(const hal::sim::CameraSimConfig& c, const planning::Viewpoint& vp, const Eigen::Vector3f& p, double& u, double& v) {
  const Eigen::Vector3d fwd = planning::view_direction(vp.pitch, vp.yaw).cast<double>();
  const Eigen::Vector3d right(std::sin(vp.yaw), -std::cos(vp.yaw), 0.0);
  const Eigen::Vector3d down = fwd.cross(right);
  const Eigen::Vector3d d = (p - vp.position).cast<double>();
  const double z = d.dot(fwd);
  if (z <= 0) return false;
  const double f = (c.width / 2.0) / std::tan(c.horizontal_fov_deg * M_PI / 360.0);
  u = f * d.dot(right) / z + (c.width - 1) / 2.0;
  v = f * d.dot(down) / z + (c.height - 1) / 2.0;
  return true;
}

TEST(PlannerCamera, WhatThePlannerCountsInViewIsInsideTheImageWithAMargin) {
  for (const hal::sim::CameraSimConfig camera : {hal::sim::CameraSimConfig{}, hal::sim::CameraSimConfig{640, 480, 70.0, 200.0}}) {
    const planning::CameraModel model = planner_camera(camera, {});
    EXPECT_FLOAT_EQ(model.max_range, planning::CameraModel{}.max_range) << "ranges and limits are kept";
    const double f = (camera.width / 2.0) / std::tan(camera.horizontal_fov_deg * M_PI / 360.0);
    // At the image centre a degree is about f * tan(1 deg) pixels; the edges keep at least
    // half the margin's worth (the margin is in angle, pixels per degree grow off-centre).
    const double margin_px = 0.5 * kPlannerEdgeMarginDeg * f * std::tan(M_PI / 180.0);
    planning::Viewpoint vp;
    vp.position = {3, -2, 6};
    vp.pitch = float(-35 * M_PI / 180);
    vp.yaw = float(40 * M_PI / 180);
    const planning::ViewFrustum frustum(vp, model);
    int admitted = 0, in_image = 0;
    for (int i = -60; i <= 60; ++i)
      for (int j = -60; j <= 60; ++j) {
        // Points 5 m out over +-60 degrees around the optical axis, facing the camera.
        const float az = float(i * M_PI / 180), el = float(j * M_PI / 180);
        const Eigen::Vector3f dir = planning::view_direction(vp.pitch + el, vp.yaw + az);
        const Eigen::Vector3f p = vp.position + 5.0F * dir;
        double u = 0, v = 0;
        const bool projects = project(camera, vp, p, u, v);
        if (projects && u >= 0 && v >= 0 && u < camera.width && v < camera.height) ++in_image;
        if (!frustum.admits(p, -dir)) continue;
        ++admitted;
        ASSERT_TRUE(projects);
        EXPECT_GE(u, margin_px) << "az " << i << " el " << j;
        EXPECT_LE(u, camera.width - 1 - margin_px) << "az " << i << " el " << j;
        EXPECT_GE(v, margin_px) << "az " << i << " el " << j;
        EXPECT_LE(v, camera.height - 1 - margin_px) << "az " << i << " el " << j;
      }
    EXPECT_GT(admitted, in_image * 6 / 10) << "the frustum spans most of the image";
  }
}

}  // namespace
}  // namespace flyco::sim_app
