// SPDX-License-Identifier: Apache-2.0
// The route's way home: with an end given, the route is ordered for its own time plus the leg
// from its last viewpoint to that end, so a viewpoint on the way home is left for last. And the
// way over the mesh where the roadmap knows no way round it.
#include <gtest/gtest.h>

#include "flyco/planning/route_planning.hpp"
#include "voxel_solids.hpp"

namespace flyco::planning {
namespace {

Viewpoint at(float x) {
  Viewpoint v;
  v.position = Eigen::Vector3f(x, 0.0F, 3.0F);
  return v;  // all facing the same way: the legs cost their travel only
}

// Three viewpoints east of the drone and one just west of it, one group each. Home lies 10 m
// west. Ending anywhere, the west one is cheapest first (2 + 4 + 2 + 2 = 10 s, then 16 s home);
// with the way home counted it is cheapest last (2 + 2 + 2 + 8 = 14 s, then 8 s home).
struct SpurOnTheWayHome {
  Viewpoint drone = at(0.0F);
  std::vector<Viewpoint> viewpoints{at(2.0F), at(4.0F), at(6.0F), at(-2.0F)};
  Eigen::Vector3f home{-10.0F, 0.0F, 3.0F};
  SurfaceMesh empty;
  TriangleBvh bvh;
  std::vector<ViewpointGroup> groups() const {
    std::vector<ViewpointGroup> g(viewpoints.size());
    for (std::uint32_t i = 0; i < viewpoints.size(); ++i) g[i] = {{i}, viewpoints[i].position};
    return g;
  }
  SpurOnTheWayHome() { bvh.build(empty); }
};

TEST(RoutePlanning, AViewpointOnTheWayHomeIsLeftForLastWhenTheRouteHasAnEnd) {
  SpurOnTheWayHome s;
  const RouteOptions options;
  GlobalRoute anywhere, home;
  ASSERT_TRUE(plan_route(s.drone, s.viewpoints, s.groups(), {}, -1, s.bvh, options, nullptr, nullptr, anywhere).is_ok());
  ASSERT_TRUE(plan_route(s.drone, s.viewpoints, s.groups(), {}, -1, s.bvh, options, &s.home, nullptr, home).is_ok());
  ASSERT_EQ(anywhere.order.size(), 4U);
  ASSERT_EQ(home.order.size(), 4U);
  EXPECT_EQ(anywhere.order.front(), 3U) << "ending anywhere: the west viewpoint first";
  EXPECT_EQ(home.order.back(), 3U) << "with the way home: the west viewpoint last";
  const std::vector<std::uint32_t> east_then_west{0, 1, 2, 3};
  EXPECT_EQ(home.order, east_then_west);
  // Its time is the route's alone (the return is the mission's): longer, but 4 s less in all.
  EXPECT_NEAR(anywhere.flight_time, 10.0, 1e-3);
  EXPECT_NEAR(home.flight_time, 14.0, 1e-3);
}

TEST(RoutePlanning, TheRefinedOrderHeadsForTheEndToo) {
  SpurOnTheWayHome s;
  const RouteOptions options;
  std::vector<std::uint32_t> order{3, 0, 1, 2};  // west first: 2 + 4 + 2 + 2 s, then 16 s home
  ASSERT_TRUE(refine_order(s.drone, s.viewpoints, 0, s.bvh, options, &s.home, order).is_ok());
  ASSERT_EQ(order.size(), 4U);
  EXPECT_EQ(order.back(), 3U) << "the west viewpoint last";
  // East and back (0 1 2 3, or 2 1 0 3: the same 14 s), then 8 s home.
  double total = 0;
  Viewpoint previous = s.drone;
  for (std::uint32_t v : order) {
    total += flight_time(previous, s.viewpoints[v], options);
    previous = s.viewpoints[v];
  }
  EXPECT_NEAR(total + time_to(previous, s.home, options), 22.0, 1e-3);
  std::vector<std::uint32_t> free_end{0, 1, 2, 3};
  ASSERT_TRUE(refine_order(s.drone, s.viewpoints, 0, s.bvh, options, nullptr, free_end).is_ok());
  EXPECT_EQ(free_end.front(), 3U);
}

// No leg of the route's path, from the drone on, crosses the mesh.
void expect_every_leg_clear(const TriangleBvh& bvh, const Viewpoint& drone, const GlobalRoute& route) {
  Eigen::Vector3f at = drone.position;
  for (const RouteWaypoint& w : route.path) {
    EXPECT_FALSE(bvh.segment_blocked(at, w.pose.position)) << at.transpose() << " -> " << w.pose.position.transpose();
    at = w.pose.position;
  }
}

// The drone at one side of a building and the only viewpoint at the other: no viewpoint sees
// both, so the roadmap has no way round, and the leg is flown over the roof (2 m above it)
// instead of through the building.
TEST(RoutePlanning, ALegTheRoadmapCannotRouteRoundGoesOverTheMesh) {
  const SurfaceMesh building = test::box_block(4, 4, 4);  // x, y in [-2, 2], z in [0, 4]
  TriangleBvh bvh;
  bvh.build(building);
  Viewpoint drone, beyond;
  drone.position = Eigen::Vector3f(-6, 0, 2);
  beyond.position = Eigen::Vector3f(6, 0, 2);
  ASSERT_TRUE(bvh.segment_blocked(drone.position, beyond.position));
  const RouteOptions options;
  GlobalRoute route;
  ASSERT_TRUE(plan_route(drone, {beyond}, {{{0U}, beyond.position}}, {}, -1, bvh, options, nullptr, nullptr, route).is_ok());
  EXPECT_EQ(route.legs_over_mesh, 1U);
  EXPECT_EQ(route.legs_through_mesh, 0U);
  ASSERT_EQ(route.path.size(), 3U) << "up, across, down onto the viewpoint";
  EXPECT_EQ(route.path[0].viewpoint, -1);
  EXPECT_EQ(route.path[1].viewpoint, -1);
  EXPECT_EQ(route.path[2].viewpoint, 0);
  EXPECT_NEAR(route.path[0].pose.position.z(), 4.0F + options.over_mesh_clearance, 1e-4F);
  expect_every_leg_clear(bvh, drone, route);
  EXPECT_NEAR(route.length, 4.0 + 12.0 + 4.0, 1e-3);
}

// A 4 m cube (x, y in [-2, 2], z in [0, 4]) and, beside it, a roof slab sx by sy, 6-7 m up,
// centred at x = roof_x, y = 0: nothing holds the slab up, which the tests need no more than a
// roof over open ground.
SurfaceMesh building_beside_a_roof(float sx, float sy, float roof_x) {
  SurfaceMesh scene = test::box_block(4, 4, 4);
  SurfaceMesh roof = test::box_block(sx, sy, 1);
  for (auto& v : roof.vertices) v += Eigen::Vector3f(roof_x, 0.0F, 6.0F);
  const auto offset = std::uint32_t(scene.vertices.size());
  scene.vertices.insert(scene.vertices.end(), roof.vertices.begin(), roof.vertices.end());
  for (auto t : roof.triangles) scene.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return scene;
}

// A viewpoint deep under a wide roof (more than the 8 m step out from it to any edge): its own
// way up is blocked, so the way over starts from the drone's spot beyond the roof's edge, which
// the roadmap joins to it.
TEST(RoutePlanning, DeepUnderARoofTheWayOverClimbsFromANodeOutFromUnderIt) {
  TriangleBvh bvh;
  bvh.build(building_beside_a_roof(17, 20, -11.5F));  // the roof: x in [-20, -3], y in [-10, 10]
  Viewpoint drone, under, beyond;
  drone.position = Eigen::Vector3f(-11.3F, 12, 2);  // off the roof's grid lines
  under.position = Eigen::Vector3f(-11.3F, 0.2F, 2);
  beyond.position = Eigen::Vector3f(6, 0.2F, 2);
  const RouteOptions options;
  const float top = 7.0F + options.over_mesh_clearance;
  ASSERT_TRUE(bvh.segment_blocked(under.position, Eigen::Vector3f(-11.3F, 0.2F, top)));
  GlobalRoute route;
  ASSERT_TRUE(plan_route(drone, {under, beyond}, {{{0U}, under.position}, {{1U}, beyond.position}}, {}, -1, bvh, options, nullptr,
                         nullptr, route)
                  .is_ok());
  EXPECT_EQ(route.legs_over_mesh, 1U);
  EXPECT_EQ(route.legs_through_mesh, 0U);
  ASSERT_EQ(route.path.size(), 5U) << "under the roof, back out, up, across, down onto the far viewpoint";
  EXPECT_EQ(route.path[0].viewpoint, 0);
  EXPECT_TRUE(route.path[1].pose.position.isApprox(drone.position));
  EXPECT_TRUE(route.path[2].pose.position.isApprox(Eigen::Vector3f(-11.3F, 12, top)));
  EXPECT_TRUE(route.path[3].pose.position.isApprox(Eigen::Vector3f(6, 0.2F, top)));
  EXPECT_EQ(route.path[4].viewpoint, 1);
  expect_every_leg_clear(bvh, drone, route);
}

// A viewpoint in a recess: under the roof, with no other node that the roadmap joins to it, so
// the way over comes down beside the roof, at a spot stepped out level from the viewpoint (a
// free column, 1 m from the mesh), and flies in.
TEST(RoutePlanning, AViewpointInARecessIsReachedFromASpotSteppedOutFromUnderTheRoof) {
  TriangleBvh bvh;
  bvh.build(building_beside_a_roof(7, 4, -6.5F));  // the roof: x in [-10, -3], y in [-2, 2]
  Viewpoint drone, under;
  drone.position = Eigen::Vector3f(6, 0.2F, 2);  // beyond the building, off the grid lines
  under.position = Eigen::Vector3f(-6.3F, 0.2F, 2);
  const RouteOptions options;
  const float top = 7.0F + options.over_mesh_clearance;
  GlobalRoute route;
  ASSERT_TRUE(plan_route(drone, {under}, {{{0U}, under.position}}, {}, -1, bvh, options, nullptr, nullptr, route).is_ok());
  EXPECT_EQ(route.legs_over_mesh, 1U);
  EXPECT_EQ(route.legs_through_mesh, 0U);
  ASSERT_EQ(route.path.size(), 4U) << "up, across, down beside the roof, in under it";
  EXPECT_TRUE(route.path[0].pose.position.isApprox(Eigen::Vector3f(6, 0.2F, top)));
  const Eigen::Vector3f foot = route.path[2].pose.position;
  EXPECT_TRUE(route.path[1].pose.position.isApprox(Eigen::Vector3f(foot.x(), foot.y(), top)));
  EXPECT_FLOAT_EQ(foot.z(), under.position.z()) << "stepped out level";
  EXPECT_LE((foot - under.position).norm(), 8.0F + 1e-3F);
  EXPECT_TRUE(foot.x() > -3.0F || foot.x() < -10.0F || foot.y() > 2.0F || foot.y() < -2.0F) << "out from under the roof: " << foot.transpose();
  EXPECT_GE(bvh.closest(foot, 2.0F).distance, 1.0F);
  EXPECT_EQ(route.path[3].viewpoint, 0);
  expect_every_leg_clear(bvh, drone, route);
}

// The drone shut in by the mesh (inside a closed shed): no way out on its side, so the leg
// stays as it is, counted.
TEST(RoutePlanning, ALegFromInsideTheMeshIsCountedThroughIt) {
  SurfaceMesh scene = test::box_block(4, 4, 4);  // x, y in [-2, 2], z in [0, 4]
  for (auto& v : scene.vertices) v.x() -= 6.0F;  // x in [-8, -4]
  TriangleBvh bvh;
  bvh.build(scene);
  Viewpoint drone, beyond;
  drone.position = Eigen::Vector3f(-6.3F, 0.2F, 2);  // inside, off the grid lines
  beyond.position = Eigen::Vector3f(6.3F, 0.2F, 2);
  ASSERT_TRUE(bvh.segment_blocked(drone.position, beyond.position));
  GlobalRoute route;
  ASSERT_TRUE(plan_route(drone, {beyond}, {{{0U}, beyond.position}}, {}, -1, bvh, RouteOptions{}, nullptr, nullptr, route).is_ok());
  EXPECT_EQ(route.legs_over_mesh, 0U);
  EXPECT_EQ(route.legs_through_mesh, 1U);
  EXPECT_EQ(route.path.size(), 1U);
}

}  // namespace
}  // namespace flyco::planning
