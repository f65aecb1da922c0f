// SPDX-License-Identifier: Apache-2.0
// The prediction link's wire format: round trips within the quantisation step, the size goal,
// and refusal of every truncated, corrupted or oversized message with a message naming why.
#include <gtest/gtest.h>

#include <zstd.h>

#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "flyco/prediction/wire_codec.hpp"

namespace flyco::prediction {
namespace {

constexpr float kRequestStep = 1.0F / 32767.0F;
constexpr float kResponseStep = 4.0F / 32767.0F;

// Points on the faces of a box in the unit ball, like a building's facades.
std::vector<Eigen::Vector3f> box_surface(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5F, 0.5F);
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p(u(rng), u(rng), u(rng));
    p[int(i % 3)] = (i % 2 == 0) ? 0.5F : -0.5F;
    out.push_back(p);
  }
  return out;
}

PredictionRequest sample_request() {
  PredictionRequest r;
  r.request_id = 42;
  r.t_sample_ns = 123456789;
  r.normalisation = {{10.0, -4.0, 12.5}, 17.25};
  r.text = "scan the red-brick building";
  r.points = box_surface(2048, 1);
  r.observers = {{2.0F, 0.1F, 0.3F}, {-1.5F, 1.2F, 0.8F}};
  r.ground_z = -0.7F;
  r.camera.intrinsics = {252, 180, 210.0, 210.0, 120.5, 91.0};
  r.camera.local_from_camera.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  r.camera.local_from_camera.translation() = Eigen::Vector3d(1.9, -0.3, 0.6);
  r.image.create(180, 252);
  r.mask.create(180, 252);
  for (int y = 0; y < 180; ++y) {
    for (int x = 0; x < 252; ++x) {
      const bool in = (x - 126) * (x - 126) + (y - 90) * (y - 90) * 2 < 80 * 80;
      r.mask(y, x) = in ? 255 : 0;
      r.image(y, x) = in ? cv::Vec3b(uchar(40 + (x * 7 + y * 3) % 60), uchar(60 + (x / 9) % 40), uchar(150 + (y / 7) % 50))
                         : cv::Vec3b(0, 0, 0);
    }
  }
  return r;
}

// `a` and `b` are the same set once both are snapped to the quantisation grid (the codec
// reorders point sets).
void expect_same_set(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b, float step) {
  ASSERT_EQ(a.size(), b.size());
  auto snapped = [step](const std::vector<Eigen::Vector3f>& v) {
    std::vector<std::array<long, 3>> out;
    for (const auto& p : v) out.push_back({std::lround(p.x() / step), std::lround(p.y() / step), std::lround(p.z() / step)});
    std::sort(out.begin(), out.end());
    return out;
  };
  EXPECT_EQ(snapped(a), snapped(b));
}

TEST(WireCodec, RequestRoundTripsWithinTheQuantisationStep) {
  const PredictionRequest in = sample_request();
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_request(in, bytes).is_ok());
  PredictionRequest out;
  const auto s = decode_request(bytes, out);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(out.request_id, 42U);
  EXPECT_EQ(out.t_sample_ns, 123456789);
  EXPECT_EQ(out.text, in.text);
  EXPECT_EQ(out.normalisation.centroid, in.normalisation.centroid);
  EXPECT_EQ(out.normalisation.scale, in.normalisation.scale);
  EXPECT_FLOAT_EQ(out.ground_z, -0.7F);
  expect_same_set(in.points, out.points, kRequestStep);
  ASSERT_EQ(out.observers.size(), 2U);
  EXPECT_TRUE(out.observers[1].isApprox(in.observers[1]));
  EXPECT_EQ(out.camera.intrinsics.width, 252);
  EXPECT_NEAR(out.camera.intrinsics.cx, 120.5, 1e-4);
  EXPECT_TRUE(out.camera.local_from_camera.isApprox(in.camera.local_from_camera, 1e-5));
  EXPECT_EQ(cv::countNonZero(out.mask != in.mask), 0) << "the mask is lossless";
  cv::Mat diff;
  cv::absdiff(out.image, in.image, diff);
  EXPECT_LT(cv::mean(diff)[0], 6.0) << "JPEG at quality 80 stays close";
}

TEST(WireCodec, UnknownGroundStaysUnknownAndAnEmptyCropIsAllowed) {
  PredictionRequest in = sample_request();
  in.ground_z = std::numeric_limits<float>::quiet_NaN();
  in.image.release();
  in.mask.release();
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_request(in, bytes).is_ok());
  PredictionRequest out;
  ASSERT_TRUE(decode_request(bytes, out).is_ok());
  EXPECT_TRUE(std::isnan(out.ground_z));
  EXPECT_TRUE(out.image.empty());
}

TEST(WireCodec, AFullRequestFitsTheFortyKilobyteGoal) {
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_request(sample_request(), bytes).is_ok());
  EXPECT_LE(bytes.size(), 40U * 1024U) << bytes.size() << " bytes";
}

TEST(WireCodec, EveryTruncationIsRefusedAndLeavesTheOutputAlone) {
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_request(sample_request(), bytes).is_ok());
  PredictionRequest out;
  out.text = "untouched";
  for (std::size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 97)) {
    const auto s = decode_request(std::span(bytes).first(n), out);
    ASSERT_FALSE(s.is_ok()) << n;
    EXPECT_NE(s.message().find("prediction request"), std::string::npos) << s.message();
  }
  EXPECT_EQ(out.text, "untouched");
}

TEST(WireCodec, CorruptionIsCaughtByTheHeaderChecksOrTheFrameChecksum) {
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_request(sample_request(), bytes).is_ok());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    auto damaged = bytes;
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, bytes.size() - 1)(rng);
    if (at >= 8 && at < 16) continue;  // the request id is not protected: any value is valid
    damaged[at] = static_cast<std::uint8_t>(damaged[at] ^ (1U << (trial % 8)));
    PredictionRequest out;
    EXPECT_FALSE(decode_request(damaged, out).is_ok()) << "flip at byte " << at;
  }
  auto wrong = bytes;
  wrong[0] = 'X';
  PredictionRequest out;
  EXPECT_NE(decode_request(wrong, out).message().find("magic"), std::string::npos);
}

TEST(WireCodec, OversizedMessagesAndCountsAreRefused) {
  std::vector<std::uint8_t> huge(WireLimits::kMaxRequestBytes + 1, 0);
  PredictionRequest out;
  EXPECT_NE(decode_request(huge, out).message().find("exceed"), std::string::npos);
  PredictionRequest too_many = sample_request();
  too_many.points.resize(RequestLimits::kMaxPoints + 1, Eigen::Vector3f::Zero());
  std::vector<std::uint8_t> bytes;
  EXPECT_FALSE(encode_request(too_many, bytes).is_ok());
  EXPECT_TRUE(bytes.empty());
  PredictionRequest outside = sample_request();
  outside.points[3] = Eigen::Vector3f(1.5F, 0, 0);
  EXPECT_NE(encode_request(outside, bytes).message().find("quantisation range"), std::string::npos);
  PredictionRequest nan = sample_request();
  nan.normalisation.scale = std::nan("");
  EXPECT_FALSE(encode_request(nan, bytes).is_ok());
}

// The map's free space as the request builder grids it: 64 x 48 x 40 cells round a building,
// free outside the building's block.
FreeSpaceGrid free_round_a_block() {
  FreeSpaceGrid f;
  f.origin = Eigen::Vector3f(-0.9F, -0.7F, -0.6F);
  f.cell = 1.8F / 64.0F;
  f.nx = 64, f.ny = 48, f.nz = 40;
  f.free.resize(std::size_t(f.nx) * f.ny * f.nz);
  std::size_t idx = 0;
  for (int k = 0; k < f.nz; ++k)
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i, ++idx) f.free[idx] = (i < 12 || i > 50 || j < 9 || j > 38 || k > 30) ? 1 : 0;
  return f;
}

TEST(WireCodec, TheFreeSpaceGridRoundTripsBitForBitWithinTheSizeGoal) {
  PredictionRequest in = sample_request();
  in.free_space = free_round_a_block();
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_request(in, bytes).is_ok());
  EXPECT_LE(bytes.size(), 40U * 1024U) << bytes.size() << " bytes";
  PredictionRequest out;
  const auto s = decode_request(bytes, out);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(out.free_space.nx, 64);
  EXPECT_EQ(out.free_space.ny, 48);
  EXPECT_EQ(out.free_space.nz, 40);
  EXPECT_EQ(out.free_space.origin, in.free_space.origin);
  EXPECT_EQ(out.free_space.cell, in.free_space.cell);
  EXPECT_EQ(out.free_space.free, in.free_space.free);
}

TEST(WireCodec, AFreeSpaceGridThatDoesNotMatchItsCellsIsRefused) {
  std::vector<std::uint8_t> bytes;
  PredictionRequest short_cells = sample_request();
  short_cells.free_space = free_round_a_block();
  short_cells.free_space.free.pop_back();
  EXPECT_NE(encode_request(short_cells, bytes).message().find("free-space grid"), std::string::npos);
  EXPECT_TRUE(bytes.empty());
  PredictionRequest too_wide = sample_request();
  too_wide.free_space = free_round_a_block();
  too_wide.free_space.nx = RequestLimits::kMaxFreeCells + 1;
  too_wide.free_space.free.resize(std::size_t(too_wide.free_space.nx) * 48 * 40);
  EXPECT_NE(encode_request(too_wide, bytes).message().find("free-space grid"), std::string::npos);
  PredictionRequest nan_origin = sample_request();
  nan_origin.free_space = free_round_a_block();
  nan_origin.free_space.origin.x() = std::nanf("");
  EXPECT_NE(encode_request(nan_origin, bytes).message().find("free-space grid"), std::string::npos);
}

TEST(WireCodec, JpegFrameSizeIsReadFromTheHeaderAlone) {
  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", cv::Mat3b(120, 200, cv::Vec3b(10, 20, 30)), jpeg));
  int w = 0, h = 0;
  ASSERT_TRUE(jpeg_frame_size(jpeg, w, h));
  EXPECT_EQ(w, 200);
  EXPECT_EQ(h, 120);
  EXPECT_FALSE(jpeg_frame_size(std::span(jpeg).first(20), w, h)) << "cut before the frame header";
  const std::vector<std::uint8_t> no_frame = {0xFF, 0xD8, 0xFF, 0xDA, 0x00, 0x04, 0x00, 0x00};
  EXPECT_FALSE(jpeg_frame_size(no_frame, w, h));
}

// A request whose JPEG claims 60000 x 60000 (a decompression bomb of a hundred bytes) is
// refused on its frame header, before any decoding.
TEST(WireCodec, AJpegClaimingAnotherSizeIsRefusedBeforeDecoding) {
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_request(sample_request(), bytes).is_ok());
  const std::uint8_t* frame = bytes.data() + WireLimits::kHeaderBytes;
  const std::size_t length = bytes.size() - WireLimits::kHeaderBytes;
  std::vector<std::uint8_t> body(ZSTD_getFrameContentSize(frame, length));
  ASSERT_EQ(ZSTD_decompress(body.data(), body.size(), frame, length), body.size());
  bool patched = false;
  for (std::size_t i = 0; i + 9 < body.size() && !patched; ++i) {
    if (body[i] == 0xFF && body[i + 1] == 0xC0 && body[i + 2] == 0x00) {
      body[i + 5] = body[i + 7] = 0xEA;  // 60000 = 0xEA60
      body[i + 6] = body[i + 8] = 0x60;
      patched = true;
    }
  }
  ASSERT_TRUE(patched);
  std::vector<std::uint8_t> resealed(WireLimits::kHeaderBytes + ZSTD_compressBound(body.size()));
  std::memcpy(resealed.data(), bytes.data(), WireLimits::kHeaderBytes);
  const std::size_t n = ZSTD_compress(resealed.data() + WireLimits::kHeaderBytes, resealed.size() - WireLimits::kHeaderBytes,
                                      body.data(), body.size(), 1);
  resealed.resize(WireLimits::kHeaderBytes + n);
  const auto len = static_cast<std::uint32_t>(n);
  std::memcpy(resealed.data() + 16, &len, 4);
  PredictionRequest out;
  const auto s = decode_request(resealed, out);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("frame header"), std::string::npos) << s.message();
}

TEST(WireCodec, ARequestIsNotAResponse) {
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_request(sample_request(), bytes).is_ok());
  std::uint64_t id = 0;
  EXPECT_EQ(peek_message(bytes, id), MessageKind::kRequest);
  EXPECT_EQ(id, 42U);
  PredictionResponse res;
  EXPECT_FALSE(decode_response(bytes, res).is_ok());
}

PredictionResponse sample_response() {
  PredictionResponse r;
  r.request_id = 9;
  r.predictor = "geometric";
  r.compute_ms = 12.5F;
  r.normalisation = {{1, 2, 3}, 4};
  r.surface.points = box_surface(5000, 3);
  for (auto& p : r.surface.points) p *= 3.0F;  // beyond the unit ball, inside the +-4 range
  // A tetrahedron-strip mesh: vertices on a grid, two triangles per square.
  const int n = 40;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) r.surface.vertices.emplace_back(float(i) / n * 2 - 1, float(j) / n * 2 - 1, 0.1F * float(i % 3));
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const auto a = std::uint32_t(j * n + i);
      r.surface.triangles.push_back({a, a + 1, a + std::uint32_t(n)});
      r.surface.triangles.push_back({a + 1, a + std::uint32_t(n) + 1, a + std::uint32_t(n)});
    }
  }
  return r;
}

TEST(WireCodec, ResponseRoundTripsAndTrianglesStillNameTheSameCorners) {
  const PredictionResponse in = sample_response();
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_response(in, bytes).is_ok());
  PredictionResponse out;
  const auto s = decode_response(bytes, out);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(out.request_id, 9U);
  EXPECT_EQ(out.predictor, "geometric");
  EXPECT_FLOAT_EQ(out.compute_ms, 12.5F);
  expect_same_set(in.surface.points, out.surface.points, kResponseStep);
  ASSERT_EQ(out.surface.triangles.size(), in.surface.triangles.size());
  for (std::size_t t = 0; t < in.surface.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const auto& a = in.surface.vertices[in.surface.triangles[t][c]];
      const auto& b = out.surface.vertices[out.surface.triangles[t][c]];
      ASSERT_LE((a - b).cwiseAbs().maxCoeff(), 0.5F * kResponseStep + 1e-6F) << "triangle " << t << " corner " << c;
    }
  }
}

TEST(WireCodec, ResponseTruncationsAreRefused) {
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(encode_response(sample_response(), bytes).is_ok());
  PredictionResponse out;
  for (std::size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 131)) {
    ASSERT_FALSE(decode_response(std::span(bytes).first(n), out).is_ok()) << n;
  }
  EXPECT_TRUE(out.surface.points.empty());
}

}  // namespace
}  // namespace flyco::prediction
