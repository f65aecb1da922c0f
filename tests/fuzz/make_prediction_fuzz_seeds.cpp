// SPDX-License-Identifier: Apache-2.0
// Seeds for fuzz_prediction: two requests (one bare, one with a silhouette and a free-space
// grid) and a response made by the project's encoders, each once whole (selector byte 0) and
// once as its decompressed body (selector 1 or 2), written to <dir>/prediction/.
#include <zstd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "flyco/prediction/ground_telemetry.hpp"
#include "flyco/prediction/wire_codec.hpp"

namespace fs = std::filesystem;
using namespace flyco::prediction;

namespace {

void write(const fs::path& file, std::uint8_t selector, std::span<const std::uint8_t> bytes) {
  std::ofstream out(file, std::ios::binary);
  out.put(static_cast<char>(selector));
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::vector<std::uint8_t> body_of(const std::vector<std::uint8_t>& message) {
  const std::uint8_t* frame = message.data() + WireLimits::kHeaderBytes;
  const std::size_t length = message.size() - WireLimits::kHeaderBytes;
  std::vector<std::uint8_t> body(ZSTD_getFrameContentSize(frame, length));
  body.resize(ZSTD_decompress(body.data(), body.size(), frame, length));
  return body;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_prediction_fuzz_seeds DIR\n");
    return 2;
  }
  const fs::path dir = fs::path(argv[1]) / "prediction";
  fs::create_directories(dir);

  PredictionRequest req;
  req.request_id = 3;
  req.text = "scan the tower";
  for (int i = 0; i < 64; ++i) req.points.emplace_back(0.01F * float(i), 0.5F, -0.25F);
  req.observers.emplace_back(2.0F, 0.0F, 0.5F);
  req.ground_z = -0.5F;
  req.camera.intrinsics = {16, 12, 20, 20, 8, 6};
  req.image = cv::Mat3b(12, 16, cv::Vec3b(10, 200, 30));
  req.mask = cv::Mat1b(12, 16, 255);
  std::vector<std::uint8_t> bytes;
  if (!encode_request(req, bytes).is_ok()) return 1;
  write(dir / "request", 0, bytes);
  write(dir / "request_body", 1, body_of(bytes));
  // The same with the optional parts filled, so that mutations reach their decoders: one
  // silhouette view and a small grid of the space the map saw empty.
  PredictionRequest full = req;
  full.silhouettes.push_back({req.camera, cv::Mat1b(12, 16, 255)});
  full.free_space.origin = {-0.5F, -0.5F, -0.5F};
  full.free_space.cell = 0.25F;
  full.free_space.nx = 4, full.free_space.ny = 3, full.free_space.nz = 2;
  full.free_space.free = {1, 0, 0, 1, 1, 1, 0, 0, 1, 0, 1, 0, 0, 0, 1, 1, 1, 1, 0, 1, 0, 0, 1, 1};
  if (!encode_request(full, bytes).is_ok()) return 1;
  write(dir / "request_full", 0, bytes);
  write(dir / "request_full_body", 1, body_of(bytes));

  PredictionResponse res;
  res.request_id = 3;
  res.predictor = "geometric";
  res.surface.points = req.points;
  res.surface.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  res.surface.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  if (!encode_response(res, bytes).is_ok()) return 1;
  write(dir / "response", 0, bytes);
  write(dir / "response_body", 2, body_of(bytes));

  GroundTelemetry t;
  t.position = {1, 2, 3};
  t.battery = 0.5F;
  std::array<std::uint8_t, kTelemetryBytes> record{};
  encode_telemetry(t, record);
  write(dir / "telemetry", 3, record);
  return 0;
}
