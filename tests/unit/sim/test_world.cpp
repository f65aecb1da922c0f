// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "sim_test_scenes.hpp"

namespace flyco::hal::sim {
namespace {

using test::box;

TEST(World, RayCastHitsTheNearestObject) {
  World w;
  const auto ground = w.add_ground(50);
  const auto near_box = w.add_mesh("near", ObjectRole::kTarget, box(5, -1, 0, 6, 1, 2));
  w.add_mesh("far", ObjectRole::kClutter, box(10, -1, 0, 11, 1, 2));
  ASSERT_TRUE(w.commit());
  RayHit h = w.cast({{0, 0, 1}, {1, 0, 0}, 100});
  EXPECT_EQ(h.object_id, near_box);
  EXPECT_NEAR(h.distance, 5.0, 1e-4);
  EXPECT_NEAR(std::abs(h.normal[0]), 1.0, 1e-5);
  h = w.cast({{0, 0, 1}, {0, 0, -1}, 100});
  EXPECT_EQ(h.object_id, ground);
  EXPECT_NEAR(h.distance, 1.0, 1e-5);
  EXPECT_EQ(w.cast({{0, 0, 1}, {0, 0, 1}, 100}).object_id, 0U) << "sky";
  EXPECT_EQ(w.cast({{0, 0, 1}, {1, 0, 0}, 4}).object_id, 0U) << "beyond t_max";
  EXPECT_EQ(w.object(near_box)->role, ObjectRole::kTarget);
}

TEST(World, PacketCastAgreesWithSingleRays) {
  World w;
  w.add_ground(50);
  w.add_mesh("b", ObjectRole::kTarget, box(3, -2, 0, 4, 2, 3));
  ASSERT_TRUE(w.commit());
  std::vector<Ray> rays;
  for (int i = 0; i < 37; ++i) {  // not a multiple of the packet size
    const float a = -0.6F + 0.033F * float(i);
    rays.push_back({{0, 0, 1}, {std::cos(a), std::sin(a), -0.05F}, 100});
    const float n = std::sqrt(rays.back().direction[0] * rays.back().direction[0] +
                              rays.back().direction[1] * rays.back().direction[1] + 0.0025F);
    for (auto& c : rays.back().direction) c /= n;
  }
  std::vector<RayHit> hits(rays.size());
  w.cast(rays, hits);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const RayHit one = w.cast(rays[i]);
    EXPECT_EQ(hits[i].object_id, one.object_id) << i;
    EXPECT_NEAR(hits[i].distance, one.distance, 1e-4) << i;
  }
}

TEST(World, ClearanceIsTheDistanceToTheNearestSurface) {
  World w;
  w.add_ground(50);
  const auto b = w.add_mesh("b", ObjectRole::kClutter, box(0, 0, 0, 2, 2, 2));
  ASSERT_TRUE(w.commit());
  std::uint32_t id = 0;
  EXPECT_NEAR(w.clearance({3, 1, 1}, 10, false, &id), 1.0, 1e-5);  // face
  EXPECT_EQ(id, b);
  EXPECT_NEAR(w.clearance({3, 3, 1}, 10), std::sqrt(2.0), 1e-5);   // edge
  EXPECT_NEAR(w.clearance({3, 3, 3}, 10), std::sqrt(3.0), 1e-5);   // corner
  EXPECT_NEAR(w.clearance({10, 10, 0.5}, 5), 5.0, 1e-9) << "capped; ground left out";
  EXPECT_NEAR(w.clearance({10, 10, 0.5}, 5, true), 0.5, 1e-5) << "ground included";
}

TEST(World, LoadsTheBundledMeshes) {
  World w;
  std::uint32_t id = 0;
  const std::string dir = std::string(FLYCO_SOURCE_DIR) + "/hal/sim/scenes/default/";
  ASSERT_TRUE(w.load_mesh(dir + "fire_station.obj", "fire_station", ObjectRole::kTarget, {{25, 0, 0}, M_PI / 2, 1}, id));
  ASSERT_TRUE(w.commit());
  const WorldObject* o = w.object(id);
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->mesh.triangles.size(), 1682U);
  EXPECT_EQ(o->mesh.colours.size(), o->mesh.triangles.size());
  float zmax = 0;
  for (const auto& v : o->mesh.vertices) zmax = std::max(zmax, v[2]);
  EXPECT_NEAR(zmax, 11.4, 0.2);  // the station's height from SOURCE.txt
  EXPECT_EQ(w.cast({{0, 0, 3}, {1, 0, 0}, 100}).object_id, id);
}

TEST(World, BadMeshFilesAreClearErrors) {
  World w;
  std::uint32_t id = 0;
  platform::Status s = w.load_mesh("/nonexistent/x.obj", "x", ObjectRole::kTarget, {}, id);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("/nonexistent/x.obj"), std::string::npos) << s.message();
  const std::string path = "/tmp/flyco-empty-" + std::to_string(::getpid()) + ".obj";
  {
    std::ofstream f(path);
    f << "# nothing here\nv 0 0 0\n";
  }
  s = w.load_mesh(path, "empty", ObjectRole::kTarget, {}, id);
  std::remove(path.c_str());
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
}

}  // namespace
}  // namespace flyco::hal::sim

namespace flyco::hal::sim {
namespace {

// The same unit square (two triangles) in every mesh format the simulator accepts.
TEST(World, LoadsObjPlyStlAndOff) {
  const std::string base = "/tmp/flyco-mesh-" + std::to_string(::getpid());
  const std::pair<std::string, std::string> files[] = {
      {".obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n"},
      {".off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"},
      {".ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
               "3 0 1 2\n3 0 2 3\n"},
      {".stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n"
               "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n"},
  };
  for (const auto& [ext, text] : files) {
    const std::string path = base + ext;
    {
      std::ofstream f(path);
      f << text;
    }
    World w;
    std::uint32_t id = 0;
    const platform::Status s = w.load_mesh(path, "square", ObjectRole::kTarget, {{0, 0, 2}, 0, 3}, id);
    std::remove(path.c_str());
    ASSERT_TRUE(s) << ext << ": " << s.message();
    ASSERT_TRUE(w.commit());
    EXPECT_EQ(w.object(id)->mesh.triangles.size(), 2U) << ext;
    // Scaled by 3 and lifted to z = 2: a ray up from (1.5, 1.5, 0) hits it at 2 m.
    const RayHit h = w.cast({{1.5F, 1.5F, 0}, {0, 0, 1}, 10});
    EXPECT_EQ(h.object_id, id) << ext;
    EXPECT_NEAR(h.distance, 2.0, 1e-4) << ext;
  }
}

}  // namespace
}  // namespace flyco::hal::sim
