// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <vector>

#include "flyco/hal/dji_rsdk/protocol.hpp"

namespace flyco::hal::dji_rsdk {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes encode(std::uint8_t type, std::array<std::uint8_t, 2> seq, std::uint8_t set, std::uint8_t id,
             const Bytes& data) {
  std::array<std::uint8_t, kMaxFrame> buf{};
  const std::size_t n = encode_frame(buf, type, seq, set, id, data);
  return Bytes(buf.begin(), buf.begin() + static_cast<long>(n));
}

TEST(RsdkProtocol, PdfSamplePositionFrame) {
  PositionCommand c;
  c.yaw = 0x20;
  c.roll = 0x30;
  c.pitch = 0x40;
  c.ignore_roll = false;
  c.time_for_action = 0x14;
  std::array<std::uint8_t, 16> payload{};
  const std::size_t n = encode_position_payload(payload, c);
  const Bytes frame = encode(kCmdTypeRequest, {0x22, 0x11}, kCmdSetGimbal, cmd::kPositionControl,
                             Bytes(payload.begin(), payload.begin() + static_cast<long>(n)));
  const Bytes expected = {0xAA, 0x1A, 0x00, 0x03, 0x00, 0x00, 0x00, 0x00, 0x22, 0x11, 0xA2, 0x42, 0x0E,
                          0x00, 0x20, 0x00, 0x30, 0x00, 0x40, 0x00, 0x01, 0x14, 0x7B, 0x40, 0x97, 0xBE};
  EXPECT_EQ(frame, expected);
}

TEST(RsdkProtocol, ReferenceGetAttitudeAndSpeedFrames) {
  const Bytes query = encode(kCmdTypeRequest, seq_bytes(3), kCmdSetGimbal, cmd::kGetAngles, {0x01});
  EXPECT_EQ(query, (Bytes{0xaa, 0x13, 0x00, 0x03, 0x00, 0x00, 0x00, 0x00, 0x03, 0x00, 0x10, 0x4e, 0x0e,
                          0x02, 0x01, 0x08, 0x9f, 0xb2, 0x07}));
  SpeedCommand s;
  s.yaw = 100;
  std::array<std::uint8_t, 16> payload{};
  const std::size_t n = encode_speed_payload(payload, s);
  const Bytes speed = encode(kCmdTypeRequest, seq_bytes(4), kCmdSetGimbal, cmd::kSpeedControl,
                             Bytes(payload.begin(), payload.begin() + static_cast<long>(n)));
  EXPECT_EQ(speed, (Bytes{0xaa, 0x19, 0x00, 0x03, 0x00, 0x00, 0x00, 0x00, 0x04, 0x00, 0x6c, 0xde, 0x0e,
                          0x01, 0x64, 0x00, 0x00, 0x00, 0x00, 0x00, 0x88, 0x30, 0x23, 0xa6, 0xa6}));
}

TEST(RsdkProtocol, DecodeRoundTripAndRejections) {
  const Bytes frame = encode(kCmdTypeRequest, {7, 0}, kCmdSetGimbal, cmd::kGetAngles, {0x01});
  Frame f;
  ASSERT_EQ(decode_frame(frame, f), FrameError::kNone);
  EXPECT_EQ(f.cmd_set, kCmdSetGimbal);
  EXPECT_EQ(f.cmd_id, cmd::kGetAngles);
  ASSERT_EQ(f.data.size(), 1U);
  EXPECT_FALSE(f.is_reply());
  auto with = [&](auto change) {
    Bytes m = frame;
    change(m);
    Frame out;
    return decode_frame(m, out);
  };
  EXPECT_EQ(with([](Bytes& m) { m.resize(10); }), FrameError::kTruncated);
  EXPECT_EQ(with([](Bytes& m) { m.pop_back(); }), FrameError::kTruncated);
  EXPECT_EQ(with([](Bytes& m) { m.push_back(0); }), FrameError::kBadLength);
  EXPECT_EQ(with([](Bytes& m) { m[0] = 0x55; }), FrameError::kBadSof);
  EXPECT_EQ(with([](Bytes& m) { m[1] = 5; }), FrameError::kBadLength);
  EXPECT_EQ(with([](Bytes& m) { m[8] ^= 1; }), FrameError::kHeaderCrc);
  EXPECT_EQ(with([](Bytes& m) { m[14] ^= 1; }), FrameError::kFrameCrc);
}

TEST(RsdkProtocol, BothReplyLayoutsParse) {
  AnglesReply r;
  r.ret = 0;
  r.data_type = 1;
  r.yaw = 123;
  r.roll = -4;
  r.pitch = -450;
  for (auto order : {LegacyAngleOrder::kYawRollPitch, LegacyAngleOrder::kYawPitchRoll}) {
    std::array<std::uint8_t, kAnglesReplySize> payload{};
    ASSERT_EQ(encode_angles_reply(payload, r, order), kAnglesReplySize);
    for (auto layout : {ReplyLayout::kLegacy, ReplyLayout::kWithCmdPrefix}) {
      std::array<std::uint8_t, kMaxFrame> buf{};
      const std::size_t n = encode_reply(buf, {9, 0}, kCmdSetGimbal, cmd::kGetAngles, payload, layout);
      EXPECT_EQ(n, layout == ReplyLayout::kLegacy ? 24U : 26U);  // sizes the sources report
      Frame f;
      ASSERT_EQ(decode_frame(std::span(buf).first(n), f), FrameError::kNone);
      EXPECT_TRUE(f.is_reply());
      const auto p = parse_reply(f, kCmdSetGimbal, cmd::kGetAngles, kAnglesReplySize);
      AnglesReply back;
      ASSERT_TRUE(decode_angles_reply(p, order, back));
      EXPECT_EQ(back.yaw, 123);
      EXPECT_EQ(back.roll, -4);
      EXPECT_EQ(back.pitch, -450);
    }
  }
  // A one-byte return-code reply in the legacy layout is the shortest frame there is (17 B).
  const std::uint8_t ok[1] = {0};
  std::array<std::uint8_t, kMaxFrame> buf{};
  const std::size_t n = encode_reply(buf, {1, 0}, kCmdSetGimbal, cmd::kSpeedControl, ok, ReplyLayout::kLegacy);
  EXPECT_EQ(n, 17U);
  Frame f;
  ASSERT_EQ(decode_frame(std::span(buf).first(n), f), FrameError::kNone);
  const auto code = parse_reply(f, kCmdSetGimbal, cmd::kSpeedControl, 1);
  ASSERT_EQ(code.size(), 1U);
  EXPECT_EQ(code[0], 0);
}

TEST(RsdkProtocol, ReassemblesFromCanChunksAndResynchronises) {
  const Bytes a = encode(kCmdTypeRequest, {1, 0}, kCmdSetGimbal, cmd::kGetAngles, {0x01});
  const Bytes b = encode(kCmdTypeRequest, {2, 0}, kCmdSetGimbal, cmd::kSpeedControl, {1, 2, 3, 4, 5, 6, 0x88});
  Bytes corrupted = a;
  corrupted[15] ^= 0xFF;
  std::vector<Bytes> chunks;
  for (const Bytes* frame : std::initializer_list<const Bytes*>{&a, &corrupted, &b}) {
    for_each_can_chunk(*frame, [&](std::span<const std::uint8_t> c) {
      EXPECT_LE(c.size(), 8U);
      chunks.emplace_back(c.begin(), c.end());
    });
  }
  chunks.insert(chunks.begin(), Bytes{0x00, 0x13, 0x37});  // noise before the first frame
  Reassembler r;
  std::vector<std::uint8_t> seqs;
  for (const auto& c : chunks) r.push(c, [&](const Frame& f) { seqs.push_back(f.seq[0]); });
  EXPECT_EQ(seqs, (std::vector<std::uint8_t>{1, 2}));
  EXPECT_EQ(r.stats().frames, 2U);
  EXPECT_GE(r.stats().bad_frames, 1U);
  EXPECT_GE(r.stats().skipped_bytes, 3U);
}

}  // namespace
}  // namespace flyco::hal::dji_rsdk
