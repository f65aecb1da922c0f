// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <limits>

#include "flyco/planning/surface_mesh.hpp"

namespace flyco::planning {
namespace {

// A closed 2 x 2 x 2 m cube, triangles counter-clockwise seen from outside.
SurfaceMesh cube() {
  SurfaceMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back((i & 1) ? 2.0F : 0.0F, (i & 2) ? 2.0F : 0.0F, (i & 4) ? 2.0F : 0.0F);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TEST(SurfaceMesh, AClosedManifoldPasses) {
  MeshCheck c;
  ASSERT_TRUE(check_mesh(cube(), &c).is_ok());
  EXPECT_NEAR(c.area, 24.0, 1e-9);
  EXPECT_EQ(c.boundary_edges, 0U);
  const auto n = vertex_normals(cube());
  // Corner 7 (2, 2, 2): its normal points out along the diagonal.
  EXPECT_GT(n[7].dot(Eigen::Vector3f(1, 1, 1).normalized()), 0.99F);
  EXPECT_GT(n[0].dot(Eigen::Vector3f(-1, -1, -1).normalized()), 0.99F);
}

TEST(SurfaceMesh, DegenerateMeshesAreRefusedWithWhatAndWhere) {
  EXPECT_NE(check_mesh({}).message().find("empty"), std::string::npos);
  SurfaceMesh m = cube();
  m.vertices[5].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(check_mesh(m).message().find("vertex 5 is not finite"), std::string::npos);
  m = cube();
  m.triangles[3][1] = 99;
  EXPECT_NE(check_mesh(m).message().find("triangle 3 uses vertex 99 of 8"), std::string::npos);
  m = cube();
  m.triangles.push_back({0, 0, 1});
  EXPECT_NE(check_mesh(m).message().find("zero area, the first is triangle 12"), std::string::npos);
  m = cube();
  m.triangles.pop_back();  // a hole of three edges
  MeshCheck c;
  const platform::Status open = check_mesh(m, &c);
  EXPECT_NE(open.message().find("not closed"), std::string::npos) << open.message();
  EXPECT_EQ(c.boundary_edges, 3U);
  m = cube();
  m.vertices.emplace_back(1.0F, -1.0F, 0.0F);
  m.triangles.push_back({0, 1, 8});  // a fin on the cube's edge (0, 1)
  m.triangles.push_back({1, 0, 8});  // closed on itself, so only the fin's shared edge is wrong
  const platform::Status fin = check_mesh(m, &c);
  EXPECT_NE(fin.message().find("not a manifold"), std::string::npos) << fin.message();
  EXPECT_NE(fin.message().find("(0, 1)"), std::string::npos) << fin.message();
}

}  // namespace
}  // namespace flyco::planning
