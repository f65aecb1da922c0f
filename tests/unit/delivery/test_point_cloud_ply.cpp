// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "flyco/delivery/point_cloud_ply.hpp"

namespace flyco::delivery {
namespace {

namespace fs = std::filesystem;

TEST(PointCloudPly, WritesAHeaderAndPackedFloats) {
  const fs::path path = fs::temp_directory_path() / ("cloud-" + std::to_string(::getpid()) + ".ply");
  const std::vector<Eigen::Vector3f> points{{1, 2, 3}, {-4.5F, 0.25F, 7}};
  const std::vector<float> shares{0.9F, 0.6F};
  ASSERT_TRUE(write_point_cloud_ply(path, points, shares, "target_share").is_ok());
  std::ifstream in(path, std::ios::binary);
  std::stringstream all;
  all << in.rdbuf();
  const std::string bytes = all.str();
  const std::string end = "end_header\n";
  const auto body = bytes.find(end);
  ASSERT_NE(body, std::string::npos);
  const std::string header = bytes.substr(0, body);
  EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0U);
  EXPECT_NE(header.find("element vertex 2\n"), std::string::npos);
  EXPECT_NE(header.find("property float target_share\n"), std::string::npos);
  ASSERT_EQ(bytes.size() - body - end.size(), 2 * 4 * sizeof(float));
  float f[8];
  std::memcpy(f, bytes.data() + body + end.size(), sizeof f);
  EXPECT_EQ(f[0], 1);
  EXPECT_EQ(f[3], 0.9F);
  EXPECT_EQ(f[4], -4.5F);
  EXPECT_EQ(f[7], 0.6F);
  fs::remove(path);
}

TEST(PointCloudPly, RefusesMismatchedValuesAndLeavesNoFile) {
  const fs::path path = fs::temp_directory_path() / ("cloud-bad-" + std::to_string(::getpid()) + ".ply");
  const std::vector<Eigen::Vector3f> points{{1, 2, 3}};
  const std::vector<float> values{1, 2};
  const platform::Status s = write_point_cloud_ply(path, points, values);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("2 values for 1 points"), std::string::npos) << s.message();
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(write_point_cloud_ply("/nonexistent-dir/x.ply", points).is_ok());
}

}  // namespace
}  // namespace flyco::delivery
