// SPDX-License-Identifier: Apache-2.0
#pragma once
// What both flyco-sim flights (the scan mission and the systems check) take from a scene and
// write at its ends: the simulator's configuration, the simulated segmentation model, the
// prompt in perception's terms, the first camera frame with the prompt drawn, and the mission
// map as OctoMap files.
#include <filesystem>

#include "flyco/hal/sim/scene.hpp"
#include "flyco/mapping/mission_octree.hpp"
#include "flyco/mission/mission_prompt.hpp"
#include "lockstep_stack.hpp"

namespace flyco::sim_app {

hal::sim::SimulatorConfig simulator_config(const hal::sim::Scene& scene);
// The scene's seed; the ground is never a segment.
perception::SimSegmenterConfig segmenter_config(const hal::sim::Scene& scene, const hal::sim::World& world);
mission::MissionPrompt mission_prompt(const hal::sim::ScenePrompt& p);
perception::Prompt perception_prompt(const mission::MissionPrompt& m);

// Before start(): the camera's view at the take-off pose, the prompt's box and clicks drawn.
void write_first_frame(LockstepStack& stack, const hal::sim::Scene& scene, const std::filesystem::path& path);
// After stop(): the map still in the window and the target map into `octree`, written as
// `base`.bt and `base`_target.bt; an error is also printed.
platform::Status write_mission_map(LockstepStack& stack, mapping::MissionOctree& octree, const std::filesystem::path& base);
// The mission's target cloud (voxel centres with their target share) as PLY.
platform::Status write_target_cloud(const mapping::TargetMap& targets, const std::filesystem::path& path);

}  // namespace flyco::sim_app
