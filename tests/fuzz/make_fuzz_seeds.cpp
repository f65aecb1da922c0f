// SPDX-License-Identifier: Apache-2.0
// Writes valid messages, made by the project's encoders, as the fuzzers' starting corpus:
// <dir>/livox/* and <dir>/rsdk/*.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "flyco/hal/dji_rsdk/protocol.hpp"
#include "flyco/hal/livox/protocol.hpp"

namespace fs = std::filesystem;
using namespace flyco::hal;

namespace {

void write(const fs::path& dir, const std::string& name, std::span<const std::uint8_t> bytes) {
  std::ofstream out(dir / name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fuzz_seeds DIR\n");
    return 2;
  }
  const fs::path livox_dir = fs::path(argv[1]) / "livox";
  const fs::path rsdk_dir = fs::path(argv[1]) / "rsdk";
  fs::create_directories(livox_dir);
  fs::create_directories(rsdk_dir);

  std::array<std::uint8_t, 2048> buf{};
  std::size_t n = livox::encode_command(buf, 0, livox::CommandId::kDiscovery, livox::CommandType::kRequest,
                                        livox::Sender::kHost, {});
  write(livox_dir, "discovery", {buf.data(), n});
  livox::ParamSetBuilder params;
  params.add_host_config(livox::key::kPointHostConfig, {192, 168, 1, 5}, 56301, 56300)
      .add_u8(livox::key::kWorkTargetMode, 1);
  n = livox::encode_command(buf, 7, livox::CommandId::kParamSet, livox::CommandType::kRequest,
                            livox::Sender::kHost, params.data());
  write(livox_dir, "param_set", {buf.data(), n});
  std::vector<LidarPoint> points(96);
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = {float(i) * 0.1F, 2.0F, -1.0F, 0, 10, 0};
  for (auto type : {livox::DataType::kCartesianHigh, livox::DataType::kCartesianLow, livox::DataType::kSpherical}) {
    livox::PacketHeader h;
    h.data_type = type;
    h.time_interval = 4800;
    n = livox::encode_point_packet(buf, h, points);
    write(livox_dir, "points_" + std::to_string(int(type)), {buf.data(), n});
  }
  n = livox::encode_imu_packet(buf, {}, {{0.1F, 0.2F, 0.3F}, {0, 0, 1}});
  write(livox_dir, "imu", {buf.data(), n});

  const std::uint8_t attitude_kind[1] = {1};
  n = dji_rsdk::encode_frame(buf, dji_rsdk::kCmdTypeRequest, {3, 0}, dji_rsdk::kCmdSetGimbal,
                             dji_rsdk::cmd::kGetAngles, attitude_kind);
  write(rsdk_dir, "get_angles", {buf.data(), n});
  dji_rsdk::AnglesReply r{0, 1, 100, 0, -300};
  std::array<std::uint8_t, dji_rsdk::kAnglesReplySize> payload{};
  dji_rsdk::encode_angles_reply(payload, r, dji_rsdk::LegacyAngleOrder::kYawRollPitch);
  for (auto layout : {dji_rsdk::ReplyLayout::kLegacy, dji_rsdk::ReplyLayout::kWithCmdPrefix}) {
    n = dji_rsdk::encode_reply(buf, {3, 0}, dji_rsdk::kCmdSetGimbal, dji_rsdk::cmd::kGetAngles, payload, layout);
    // The fuzzer reads the first byte as the chunk size; prefix one.
    std::vector<std::uint8_t> seed{7};
    seed.insert(seed.end(), buf.begin(), buf.begin() + static_cast<long>(n));
    write(rsdk_dir, "angles_reply_" + std::to_string(int(layout)), seed);
  }
  std::printf("fuzz seeds written to %s\n", argv[1]);
  return 0;
}
