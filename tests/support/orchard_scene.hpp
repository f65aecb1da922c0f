// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cluttered scene the local flight HIL test and the local planning bench share: the fire
// station (21 x 12 m, 11 m tall) centred at (25, 0), a pine (1.6 m radius at the foot, 5 m
// tall) on three legs of the route round it and an oak (10 m canopy) beside another; and that
// route, round the south-west corner and along the south face 5 m off the wall at 3 m height,
// each point a viewpoint looking at the building.
#include <string>

#include "flyco/hal/sim/world.hpp"
#include "flyco/planning/global_planning_stage.hpp"

namespace flyco::test {

inline platform::Status build_orchard(hal::sim::World& world, const std::string& scene_dir) {
  world.add_ground(200);
  std::uint32_t id = 0;
  const hal::sim::Rgb brick{150, 62, 45};
  if (auto s = world.load_mesh(scene_dir + "/fire_station.obj", "fire_station", hal::sim::ObjectRole::kTarget, {{25, 0, 0}, 0, 1}, id,
                               &brick);
      !s)
    return s;
  const struct {
    const char* mesh;
    double x, y;
  } trees[] = {{"pine_tree", 7.5, -4.5}, {"pine_tree", 22.5, -11}, {"pine_tree", 38, -6.5}, {"oak_tree", 14, -19}};
  for (const auto& t : trees)
    if (auto s = world.load_mesh(scene_dir + "/" + t.mesh + ".obj", t.mesh, hal::sim::ObjectRole::kClutter, {{t.x, t.y, 0}, 0, 1}, id);
        !s)
      return s;
  return world.commit();
}

inline planning::GlobalPath route_round_the_station() {
  planning::GlobalPath p;
  const planning::GlobalPathPoint points[] = {{6, 0, 3, -0.15F, 0.0F, 0},        {9, -9, 3, -0.2F, 0.6F, 1},
                                              {18, -11, 3, -0.1F, 1.5708F, 2},   {27, -11, 3, -0.1F, 1.5708F, 3},
                                              {36, -11, 3, -0.2F, 2.0F, 4},      {40, -2, 3, -0.15F, 3.1416F, 5}};
  for (const auto& q : points) p.points[p.count++] = q;
  p.cycle = 1;
  return p;
}

}  // namespace flyco::test
