// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/dji_rsdk/protocol.hpp"

#include <algorithm>
#include <cstring>

#include "flyco/hal/byte_io.hpp"
#include "flyco/hal/checksums.hpp"

namespace flyco::hal::dji_rsdk {

const char* describe(FrameError e) {
  switch (e) {
    case FrameError::kNone: return "ok";
    case FrameError::kTruncated: return "truncated";
    case FrameError::kBadSof: return "bad start-of-frame byte";
    case FrameError::kBadLength: return "length field does not match the frame";
    case FrameError::kHeaderCrc: return "header CRC-16 mismatch";
    case FrameError::kFrameCrc: return "frame CRC-32 mismatch";
    case FrameError::kEncrypted: return "encrypted frame (not supported)";
  }
  return "?";
}

namespace {

// Header, then `prefix` and `data` as the body, then the CRC-32.
std::size_t encode_parts(std::span<std::uint8_t> out, std::uint8_t cmd_type,
                         std::array<std::uint8_t, 2> seq, std::span<const std::uint8_t> prefix,
                         std::span<const std::uint8_t> data) {
  const std::size_t total = kHeaderSize + prefix.size() + data.size() + 4;
  if (total < kMinFrame || total > kMaxFrame || out.size() < total) return 0;
  std::uint8_t* p = out.data();
  p[0] = kSof;
  store_le<std::uint16_t>(p + 1, static_cast<std::uint16_t>(total & 0x3FF));  // version 0
  p[3] = cmd_type;
  p[4] = 0;  // not encrypted
  p[5] = p[6] = p[7] = 0;
  p[8] = seq[0];
  p[9] = seq[1];
  store_le<std::uint16_t>(p + 10, crc16_dji({p, 10}));
  if (!prefix.empty()) std::memcpy(p + kHeaderSize, prefix.data(), prefix.size());
  if (!data.empty()) std::memcpy(p + kHeaderSize + prefix.size(), data.data(), data.size());
  store_le<std::uint32_t>(p + total - 4, crc32_dji({p, total - 4}));
  return total;
}

}  // namespace

std::size_t encode_frame(std::span<std::uint8_t> out, std::uint8_t cmd_type,
                         std::array<std::uint8_t, 2> seq, std::uint8_t cmd_set, std::uint8_t cmd_id,
                         std::span<const std::uint8_t> data) {
  const std::uint8_t prefix[2] = {cmd_set, cmd_id};
  return encode_parts(out, cmd_type, seq, prefix, data);
}

FrameError decode_frame(std::span<const std::uint8_t> in, Frame& out) {
  if (in.size() < kMinFrame) return FrameError::kTruncated;
  const std::uint8_t* p = in.data();
  if (p[0] != kSof) return FrameError::kBadSof;
  const std::size_t length = load_le<std::uint16_t>(p + 1) & 0x3FF;
  if (length < kMinFrame) return FrameError::kBadLength;
  if (length > in.size()) return FrameError::kTruncated;
  if (length != in.size()) return FrameError::kBadLength;
  if (load_le<std::uint16_t>(p + 10) != crc16_dji({p, 10})) return FrameError::kHeaderCrc;
  if (load_le<std::uint32_t>(p + length - 4) != crc32_dji({p, length - 4})) return FrameError::kFrameCrc;
  if ((p[4] >> 5) != 0) return FrameError::kEncrypted;
  out.cmd_type = p[3];
  out.seq = {p[8], p[9]};
  out.body = in.subspan(kHeaderSize, length - kHeaderSize - 4);
  out.cmd_set = out.body[0];
  out.cmd_id = out.body.size() > 1 ? out.body[1] : 0;
  out.data = out.body.size() > 2 ? out.body.subspan(2) : std::span<const std::uint8_t>{};
  return FrameError::kNone;
}

std::span<const std::uint8_t> parse_reply(const Frame& reply, std::uint8_t cmd_set,
                                          std::uint8_t cmd_id, std::size_t expected_size) {
  // Legacy (PDF v2.2): the body is the payload itself. Newer firmware: CmdSet, CmdID, payload.
  const auto body = reply.body;
  if (body.size() == expected_size) return body;
  if (body.size() == expected_size + 2 && body[0] == cmd_set && body[1] == cmd_id)
    return body.subspan(2);
  return {};
}

std::size_t encode_reply(std::span<std::uint8_t> out, std::array<std::uint8_t, 2> seq,
                         std::uint8_t cmd_set, std::uint8_t cmd_id,
                         std::span<const std::uint8_t> payload, ReplyLayout layout) {
  const std::uint8_t type = kCmdTypeRequest | kCmdTypeReplyBit;
  if (layout == ReplyLayout::kWithCmdPrefix) return encode_frame(out, type, seq, cmd_set, cmd_id, payload);
  // Legacy: the payload starts right after the header, where a command has CmdSet and CmdID.
  return encode_parts(out, type, seq, {}, payload);
}

std::size_t encode_position_payload(std::span<std::uint8_t> out, const PositionCommand& c) {
  ByteWriter w(out);
  std::uint8_t ctrl = c.absolute ? 0x01 : 0x00;
  if (c.ignore_yaw) ctrl |= 0x02;
  if (c.ignore_roll) ctrl |= 0x04;
  if (c.ignore_pitch) ctrl |= 0x08;
  w.put(c.yaw).put(c.roll).put(c.pitch).put(ctrl).put(c.time_for_action);
  return w.ok() ? w.size() : 0;
}

std::size_t encode_speed_payload(std::span<std::uint8_t> out, const SpeedCommand& c) {
  ByteWriter w(out);
  // bit 7: take over speed control; bit 3: ignore the camera's focal length (ArduPilot: 0x88).
  const std::uint8_t ctrl = c.take_control ? 0x88 : 0x08;
  w.put(c.yaw).put(c.roll).put(c.pitch).put(ctrl);
  return w.ok() ? w.size() : 0;
}

bool decode_angles_reply(std::span<const std::uint8_t> payload, LegacyAngleOrder order,
                         AnglesReply& out) {
  if (payload.size() != kAnglesReplySize) return false;
  out.ret = payload[0];
  out.data_type = payload[1];
  out.yaw = load_le<std::int16_t>(payload.data() + 2);
  const auto a = load_le<std::int16_t>(payload.data() + 4);
  const auto b = load_le<std::int16_t>(payload.data() + 6);
  if (order == LegacyAngleOrder::kYawRollPitch) {
    out.roll = a;
    out.pitch = b;
  } else {
    out.pitch = a;
    out.roll = b;
  }
  return true;
}

std::size_t encode_angles_reply(std::span<std::uint8_t> out, const AnglesReply& r,
                                LegacyAngleOrder order) {
  ByteWriter w(out);
  w.put(r.ret).put(r.data_type).put(r.yaw);
  if (order == LegacyAngleOrder::kYawRollPitch) {
    w.put(r.roll).put(r.pitch);
  } else {
    w.put(r.pitch).put(r.roll);
  }
  return w.ok() ? w.size() : 0;
}

void Reassembler::drop_front(std::size_t n) {
  n = std::min(n, size_);
  std::memmove(buf_.data(), buf_.data() + n, size_ - n);
  size_ -= n;
}

}  // namespace flyco::hal::dji_rsdk
