// SPDX-License-Identifier: Apache-2.0
#include "scene_setup.hpp"

#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "flyco/delivery/point_cloud_ply.hpp"

namespace flyco::sim_app {

hal::sim::SimulatorConfig simulator_config(const hal::sim::Scene& scene) {
  hal::sim::SimulatorConfig config;
  config.lidar = scene.lidar;
  config.lidar_mount = scene.lidar_mount;
  if (scene.lidar_mount == hal::LidarMount::kInverted) config.lidar_offset = hal::sim::kUnderBodyLidarOffset;
  config.camera = scene.camera;
  config.vehicle = scene.vehicle;
  config.start = scene.takeoff_position;
  config.start_yaw = scene.takeoff_yaw;
  return config;
}

perception::SimSegmenterConfig segmenter_config(const hal::sim::Scene& scene, const hal::sim::World& world) {
  perception::SimSegmenterConfig model;
  model.seed = scene.seed;
  for (const auto& o : world.objects())
    if (o.role == hal::sim::ObjectRole::kGround) model.ignore_ids.push_back(std::uint16_t(o.id));
  return model;
}

mission::MissionPrompt mission_prompt(const hal::sim::ScenePrompt& p) {
  mission::MissionPrompt m;
  m.text = p.text;
  if (p.box) m.boxes.push_back({float((*p.box)[0]), float((*p.box)[1]), float((*p.box)[2]), float((*p.box)[3])});
  for (const auto& c : p.clicks) m.clicks.push_back({float(c[0]), float(c[1])});
  return m;
}

perception::Prompt perception_prompt(const mission::MissionPrompt& m) {
  perception::Prompt p;
  p.text = m.text;
  for (const auto& b : m.boxes) p.boxes.emplace_back(b[0], b[1], b[2] - b[0], b[3] - b[1]);
  for (const auto& c : m.clicks) p.points.push_back({cv::Point2f(c[0], c[1]), true});
  return p;
}

void write_first_frame(LockstepStack& stack, const hal::sim::Scene& scene, const std::filesystem::path& path) {
  hal::sim::RenderedImage img;
  stack.sim().render({.colour = true}, img);
  cv::Mat m(img.intrinsics.height, img.intrinsics.width, CV_8UC3, img.bgr.data());
  cv::Mat out = m.clone();
  if (scene.prompt.box) {
    const auto& b = *scene.prompt.box;
    cv::rectangle(out, {b[0], b[1]}, {b[2], b[3]}, {0, 255, 0}, 2);
  }
  for (const auto& c : scene.prompt.clicks) cv::circle(out, {c[0], c[1]}, 4, {0, 255, 0}, -1);
  cv::imwrite(path.string(), out);
}

platform::Status write_mission_map(LockstepStack& stack, mapping::MissionOctree& octree, const std::filesystem::path& base) {
  octree.absorb(*stack.mutable_map());
  octree.absorb_targets(stack.mapping()->targets());
  platform::Status written = octree.write(base.string());
  if (!written) std::fprintf(stderr, "flyco-sim: %s\n", written.message().c_str());
  return written;
}

platform::Status write_target_cloud(const mapping::TargetMap& targets, const std::filesystem::path& path) {
  std::vector<mapping::TargetVoxel> voxels;
  targets.export_voxels(voxels);
  std::vector<Eigen::Vector3f> points;
  std::vector<float> shares;
  for (const mapping::TargetVoxel& v : voxels) {
    points.push_back(v.centre);
    shares.push_back(v.share);
  }
  return delivery::write_point_cloud_ply(path, points, shares, "target_share");
}

}  // namespace flyco::sim_app
