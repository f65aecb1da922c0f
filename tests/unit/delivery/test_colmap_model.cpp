// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "flyco/delivery/colmap_model.hpp"

namespace flyco::delivery {
namespace {

namespace fs = std::filesystem;

class ColmapModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("colmap-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const char* name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  fs::path dir_;
};

hal::CameraIntrinsics camera() {
  hal::CameraIntrinsics c;
  c.width = 640;
  c.height = 360;
  c.fx = c.fy = 355.4;
  c.cx = 319.5;
  c.cy = 179.5;
  return c;
}

TEST_F(ColmapModelTest, PosesAndCameraSurviveTheRoundTrip) {
  ColmapImage a;
  a.id = 1;
  a.name = "000001.jpg";
  a.world_from_camera.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-2.0, Eigen::Vector3d::UnitX())).toRotationMatrix();
  a.world_from_camera.translation() = Eigen::Vector3d(12.5, -3.25, 6.0);
  ColmapImage b = a;
  b.id = 2;
  b.name = "000002.jpg";
  b.world_from_camera.translation().x() += 1.0;
  write("cameras.txt", colmap_cameras_text(camera()));
  write("images.txt", colmap_images_header() + colmap_image_entry(a) + colmap_image_entry(b));
  ColmapModel model;
  ASSERT_TRUE(read_colmap_model(dir_, model).is_ok());
  EXPECT_EQ(model.camera.width, 640);
  EXPECT_NEAR(model.camera.cx, 319.5, 1e-6) << "back in our pixel convention";
  ASSERT_EQ(model.images.size(), 2U);
  EXPECT_EQ(model.images[1].name, "000002.jpg");
  EXPECT_TRUE(model.images[0].world_from_camera.isApprox(a.world_from_camera, 1e-6));
  EXPECT_TRUE(model.images[1].world_from_camera.isApprox(b.world_from_camera, 1e-6));
}

TEST_F(ColmapModelTest, WritesWorldToCameraAndCOLMAPsPrincipalPoint) {
  EXPECT_NE(colmap_cameras_text(camera()).find("1 PINHOLE 640 360 355.400000 355.400000 320.000000 180.000000"), std::string::npos);
  ColmapImage a;
  a.id = 3;
  a.name = "x.jpg";
  a.world_from_camera.translation() = Eigen::Vector3d(1, 2, 3);  // identity rotation: t = -C
  EXPECT_EQ(colmap_image_entry(a), "3 1.000000000 0.000000000 0.000000000 0.000000000 -1.000000 -2.000000 -3.000000 1 x.jpg\n\n");
}

TEST_F(ColmapModelTest, ErrorsNameTheFileAndLine) {
  write("cameras.txt", "# c\n1 OPENCV 640 360 1 1 1 1 0 0 0 0\n");
  write("images.txt", colmap_images_header());
  ColmapModel model;
  platform::Status s = read_colmap_model(dir_, model);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("cameras.txt:2"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("OPENCV"), std::string::npos) << s.message();

  write("cameras.txt", colmap_cameras_text(camera()));
  write("images.txt", colmap_images_header() + "1 0.5 0.5 0.5 0.5 0 0 0 1 a.jpg\n\n2 2 0 0 0 0 0 0 1 b.jpg\n\n");
  s = read_colmap_model(dir_, model);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("images.txt:7"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("unit length"), std::string::npos) << s.message();

  write("images.txt", colmap_images_header() + "1 1 0 0 0 0 0\n\n");
  s = read_colmap_model(dir_, model);
  EXPECT_NE(s.message().find("expected IMAGE_ID"), std::string::npos) << s.message();
  EXPECT_TRUE(model.images.empty()) << "nothing is half-read into the output";
  fs::remove(dir_ / "cameras.txt");
  EXPECT_NE(read_colmap_model(dir_, model).message().find("cannot read"), std::string::npos);
}

}  // namespace
}  // namespace flyco::delivery
