// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <vector>

#include "flyco/hal/livox/protocol.hpp"

namespace flyco::hal::livox {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(LivoxProtocol, DiscoveryRequestMatchesTheReferenceBytes) {
  std::array<std::uint8_t, 64> out{};
  const std::size_t n = encode_command(out, 0, CommandId::kDiscovery, CommandType::kRequest, Sender::kHost, {});
  const Bytes expected = {0xaa, 0x00, 0x18, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                          0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xc8, 0x64, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(Bytes(out.begin(), out.begin() + static_cast<long>(n)), expected);
}

TEST(LivoxProtocol, SetSamplingRequestMatchesTheReferenceBytes) {
  ParamSetBuilder b;
  b.add_u8(key::kWorkTargetMode, 0x01);
  std::array<std::uint8_t, 64> out{};
  const std::size_t n = encode_command(out, 1, CommandId::kParamSet, CommandType::kRequest, Sender::kHost, b.data());
  const Bytes expected = {0xaa, 0x00, 0x21, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00,
                          0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x35, 0x28, 0x6f, 0xd5,
                          0xe7, 0xad, 0x01, 0x00, 0x00, 0x00, 0x1a, 0x00, 0x01, 0x00, 0x01};
  EXPECT_EQ(Bytes(out.begin(), out.begin() + static_cast<long>(n)), expected);
}

TEST(LivoxProtocol, CommandRoundTripAndEveryRejection) {
  ParamSetBuilder b;
  b.add_host_config(key::kPointHostConfig, {192, 168, 1, 5}, 56301, 56300).add_u8(key::kPclDataType, 1);
  std::array<std::uint8_t, 128> buf{};
  const std::size_t n = encode_command(buf, 77, CommandId::kParamSet, CommandType::kRequest, Sender::kHost, b.data());
  const Bytes frame(buf.begin(), buf.begin() + static_cast<long>(n));
  CommandFrame f;
  ASSERT_EQ(decode_command(frame, f), ParseError::kNone);
  EXPECT_EQ(f.seq, 77U);
  EXPECT_EQ(f.cmd_id, CommandId::kParamSet);
  int keys = 0;
  EXPECT_TRUE(for_each_key_value(f.data, [&](const KeyValue& kv) {
    ++keys;
    if (kv.key == key::kPointHostConfig) {
      EXPECT_EQ(kv.value.size(), 8U);
    }
  }));
  EXPECT_EQ(keys, 2);

  auto mutated = [&](auto change) {
    Bytes m = frame;
    change(m);
    CommandFrame out;
    return decode_command(m, out);
  };
  EXPECT_EQ(mutated([](Bytes& m) { m.resize(10); }), ParseError::kTruncated);
  EXPECT_EQ(mutated([](Bytes& m) { m.pop_back(); }), ParseError::kTruncated);
  EXPECT_EQ(mutated([](Bytes& m) { m.push_back(0); }), ParseError::kBadLength);
  EXPECT_EQ(mutated([](Bytes& m) { m[0] = 0x55; }), ParseError::kBadSof);
  EXPECT_EQ(mutated([](Bytes& m) { m[1] = 1; }), ParseError::kBadVersion);
  EXPECT_EQ(mutated([](Bytes& m) { m[2] = 10; m[3] = 0; }), ParseError::kBadLength);
  EXPECT_EQ(mutated([](Bytes& m) { m[4] ^= 1; }), ParseError::kHeaderCrc);
  EXPECT_EQ(mutated([](Bytes& m) { m.back() ^= 1; }), ParseError::kDataCrc);
}

TEST(LivoxProtocol, MalformedKeyValueListIsRejected) {
  const Bytes too_short = {1, 0};
  EXPECT_FALSE(for_each_key_value(too_short, [](const KeyValue&) {}));
  const Bytes overlong = {1, 0, 0, 0, 0x1a, 0x00, 0x05, 0x00, 0x01};  // says 5 bytes, has 1
  EXPECT_FALSE(for_each_key_value(overlong, [](const KeyValue&) {}));
  const Bytes trailing = {0, 0, 0, 0, 0xff};
  EXPECT_FALSE(for_each_key_value(trailing, [](const KeyValue&) {}));
}

TEST(LivoxProtocol, DiscoveryReplyRoundTrip) {
  DiscoveryReply r;
  r.device_type = kDeviceTypeMid360;
  r.serial = {"47MDL1234567890"};
  r.ip = {192, 168, 1, 12};
  r.command_port = 56100;
  std::array<std::uint8_t, 24> buf{};
  ASSERT_EQ(encode_discovery_reply(buf, r), 24U);
  DiscoveryReply back;
  ASSERT_TRUE(decode_discovery_reply(buf, back));
  EXPECT_EQ(back.device_type, 9);
  EXPECT_STREQ(back.serial.data(), "47MDL1234567890");
  EXPECT_EQ(back.ip, r.ip);
  EXPECT_EQ(back.command_port, 56100);
  EXPECT_FALSE(decode_discovery_reply(std::span(buf).first(10), back));
}

std::vector<LidarPoint> sample_points(std::size_t n) {
  std::vector<LidarPoint> pts(n);
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].x = 1.5F + 0.25F * float(i);
    pts[i].y = -2.0F + 0.5F * float(i % 7);
    pts[i].z = 0.75F - 0.01F * float(i);
    pts[i].reflectivity = static_cast<std::uint8_t>(i * 3);
    pts[i].tag = static_cast<std::uint8_t>(i % 4);
  }
  return pts;
}

class PointFormats : public ::testing::TestWithParam<std::pair<DataType, float>> {};

TEST_P(PointFormats, PointPacketRoundTrip) {
  const auto [type, tolerance] = GetParam();
  const auto pts = sample_points(kPointsPerPacket);
  PacketHeader h;
  h.data_type = type;
  h.udp_cnt = 4242;
  h.time_interval = 4800;  // 480 us over the packet
  h.timestamp_ns = 123'456'789'000ULL;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t n = encode_point_packet(buf, h, pts);
  ASSERT_EQ(n, kPacketHeaderSize + kPointsPerPacket * point_record_size(type));
  PacketHeader back;
  std::span<const std::uint8_t> payload;
  ASSERT_EQ(decode_packet(std::span(buf).first(n), back, payload), ParseError::kNone);
  EXPECT_EQ(back.udp_cnt, 4242);
  EXPECT_EQ(back.dot_num, kPointsPerPacket);
  EXPECT_EQ(back.timestamp_ns, h.timestamp_ns);
  std::array<LidarPoint, kPointsPerPacket> out{};
  ASSERT_EQ(decode_points(back, payload, out), kPointsPerPacket);
  for (std::size_t i = 0; i < kPointsPerPacket; ++i) {
    EXPECT_NEAR(out[i].x, pts[i].x, tolerance) << i;
    EXPECT_NEAR(out[i].y, pts[i].y, tolerance) << i;
    EXPECT_NEAR(out[i].z, pts[i].z, tolerance) << i;
    EXPECT_EQ(out[i].reflectivity, pts[i].reflectivity);
    EXPECT_EQ(out[i].tag, pts[i].tag);
  }
  EXPECT_EQ(out[0].t_offset_ns, 0U);
  EXPECT_EQ(out[kPointsPerPacket - 1].t_offset_ns, 480'000U);  // last point at +time_interval
}

// Cartesian high: 1 mm; low: 1 cm; spherical: 1 mm depth and 0.01 deg at <= 28 m.
INSTANTIATE_TEST_SUITE_P(AllFormats, PointFormats,
                         ::testing::Values(std::make_pair(DataType::kCartesianHigh, 0.0006F),
                                           std::make_pair(DataType::kCartesianLow, 0.0051F),
                                           std::make_pair(DataType::kSpherical, 0.006F)));

TEST(LivoxProtocol, ImuPacketRoundTrip) {
  ImuRecord imu{{0.1F, -0.2F, 0.3F}, {0.0F, 0.01F, 1.0F}};
  PacketHeader h;
  h.timestamp_ns = 5'000'000;
  std::array<std::uint8_t, 64> buf{};
  const std::size_t n = encode_imu_packet(buf, h, imu);
  ASSERT_EQ(n, 60U);
  PacketHeader back;
  std::span<const std::uint8_t> payload;
  ASSERT_EQ(decode_packet(std::span(buf).first(n), back, payload), ParseError::kNone);
  EXPECT_EQ(back.data_type, DataType::kImu);
  const ImuRecord r = decode_imu(payload);
  EXPECT_FLOAT_EQ(r.gyro[1], -0.2F);
  EXPECT_FLOAT_EQ(r.accel[2], 1.0F);
}

TEST(LivoxProtocol, PacketRejections) {
  const auto pts = sample_points(10);
  PacketHeader h;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t n = encode_point_packet(buf, h, pts);
  const Bytes good(buf.begin(), buf.begin() + static_cast<long>(n));
  auto decode = [](const Bytes& b) {
    PacketHeader out;
    std::span<const std::uint8_t> payload;
    return decode_packet(b, out, payload);
  };
  ASSERT_EQ(decode(good), ParseError::kNone);
  auto with = [&](auto change) {
    Bytes m = good;
    change(m);
    return decode(m);
  };
  EXPECT_EQ(with([](Bytes& m) { m.resize(20); }), ParseError::kTruncated);
  EXPECT_EQ(with([](Bytes& m) { m.resize(m.size() - 1); }), ParseError::kTruncated);
  EXPECT_EQ(with([](Bytes& m) { m.push_back(0); }), ParseError::kBadLength);
  EXPECT_EQ(with([](Bytes& m) { m[0] = 1; }), ParseError::kBadVersion);
  EXPECT_EQ(with([](Bytes& m) { m[1] = 10; m[2] = 0; }), ParseError::kBadLength);
  EXPECT_EQ(with([](Bytes& m) { m[10] = 7; }), ParseError::kUnknownDataType);
  EXPECT_EQ(with([](Bytes& m) { m[40] ^= 0xFF; }), ParseError::kDataCrc);
  EXPECT_EQ(with([](Bytes& m) { m[30] ^= 0x01; }), ParseError::kDataCrc);  // time stamp is covered
  // dot_num that disagrees with the length (header-only change, CRC still valid).
  EXPECT_EQ(with([](Bytes& m) { m[5] = 11; }), ParseError::kBadPointCount);
  EXPECT_EQ(with([](Bytes& m) { m[5] = 0; }), ParseError::kBadPointCount);
}

TEST(LivoxProtocol, EncodersRefuseWhatCannotBeSent) {
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  PacketHeader h;
  EXPECT_EQ(encode_point_packet(buf, h, sample_points(97)), 0U);
  EXPECT_EQ(encode_point_packet(buf, h, {}), 0U);
  EXPECT_EQ(encode_point_packet(std::span(buf).first(100), h, sample_points(96)), 0U);
  std::array<std::uint8_t, 10> small{};
  EXPECT_EQ(encode_command(small, 0, CommandId::kDiscovery, CommandType::kRequest, Sender::kHost, {}), 0U);
}

}  // namespace
}  // namespace flyco::hal::livox
