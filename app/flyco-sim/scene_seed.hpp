// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a benchmark seed moves (issue "The closed loop", item 6): the take-off point and heading,
// the box the user draws on the first frame, the sensor noise and gusts, and the simulated
// segmentation model's failure timing. Seed 0 leaves the scene exactly as its file says.
#include <array>
#include <cstdint>
#include <optional>

#include "flyco/hal/sim/camera_sim.hpp"
#include "flyco/hal/sim/scene.hpp"
#include "flyco/hal/sim/world.hpp"

namespace flyco::sim_app {

// The take-off point moves up to 3 m from the scene's (to a spot at least 2 m from anything),
// the heading up to 15 degrees either way; the LiDAR, vehicle and segmenter draw from the seed.
hal::sim::Scene seeded_scene(const hal::sim::Scene& scene, const hal::sim::World& world, std::uint64_t seed);

// The box a user draws around the target on the first frame: the target's extent in the image
// (from the simulator's object ids) loosened by 5-25% of its size on each side, as people draw
// around a thing rather than on its outline. Nothing when the target is not in the frame.
std::optional<std::array<int, 4>> seeded_box(const hal::sim::RenderedImage& first_frame, std::uint32_t target, std::uint64_t seed);

}  // namespace flyco::sim_app
