// SPDX-License-Identifier: Apache-2.0
#pragma once
// DJI R SDK serial frames (protocol v2.2; ../shared/reference/hal-protocols.md section 2.1),
// as carried over CAN in chunks of up to 8 bytes (host -> gimbal id 0x223, gimbal -> host
// 0x222). Pure functions and a reassembler, no allocation; fuzzed by tests/fuzz/fuzz_rsdk.cpp.
//
// Two points the sources disagree on are handled both ways:
// - SEQ byte order: the driver writes it LSB first and matches replies on the raw two bytes,
//   so a gimbal that echoes them works whichever order it assumes.
// - Reply layout: newer firmware prefixes the reply payload with CmdSet and CmdID, older does
//   not; parse_reply() accepts both, telling them apart by the expected payload size.
#include <array>
#include <cstdint>
#include <span>

namespace flyco::hal::dji_rsdk {

inline constexpr std::uint32_t kCanIdToGimbal = 0x223;
inline constexpr std::uint32_t kCanIdFromGimbal = 0x222;
inline constexpr std::uint8_t kSof = 0xAA;
inline constexpr std::size_t kHeaderSize = 12;   // SOF .. CRC-16
inline constexpr std::size_t kMinFrame = 17;     // header + 1 body byte + CRC-32 (a legacy
                                                 // reply carrying only its return code)
inline constexpr std::size_t kMaxFrame = 1023;   // 10-bit length field
inline constexpr std::size_t kMaxPayload = 64;   // longest payload FlyCo sends or accepts

inline constexpr std::uint8_t kCmdSetGimbal = 0x0E;
namespace cmd {
inline constexpr std::uint8_t kPositionControl = 0x00;
inline constexpr std::uint8_t kSpeedControl = 0x01;
inline constexpr std::uint8_t kGetAngles = 0x02;
}  // namespace cmd

// CmdType byte: bits 4..0 reply policy, bit 5 set on replies. Senders use 0x03.
inline constexpr std::uint8_t kCmdTypeRequest = 0x03;
inline constexpr std::uint8_t kCmdTypeReplyBit = 0x20;

enum class FrameError : std::uint8_t { kNone, kTruncated, kBadSof, kBadLength, kHeaderCrc, kFrameCrc, kEncrypted };
const char* describe(FrameError e);

struct Frame {
  std::uint8_t cmd_type = kCmdTypeRequest;
  std::array<std::uint8_t, 2> seq{};  // raw bytes as on the wire
  std::uint8_t cmd_set = 0;
  std::uint8_t cmd_id = 0;
  std::span<const std::uint8_t> body;  // everything between the header and the CRC-32
  std::span<const std::uint8_t> data;  // body after CmdSet and CmdID (a command's payload)
  // Views into the decoded buffer.
  bool is_reply() const { return (cmd_type & kCmdTypeReplyBit) != 0; }
};

inline std::array<std::uint8_t, 2> seq_bytes(std::uint16_t seq) {
  return {static_cast<std::uint8_t>(seq & 0xFF), static_cast<std::uint8_t>(seq >> 8)};
}

// Whole frame into `out`; returns its size or 0 if it does not fit.
std::size_t encode_frame(std::span<std::uint8_t> out, std::uint8_t cmd_type,
                         std::array<std::uint8_t, 2> seq, std::uint8_t cmd_set, std::uint8_t cmd_id,
                         std::span<const std::uint8_t> data);
FrameError decode_frame(std::span<const std::uint8_t> in, Frame& out);

// Reply payload (return code first) of a reply to (cmd_set, cmd_id) whose payload in the PDF's
// layout is `expected_size` bytes; accepts the newer layout with the CmdSet/CmdID prefix.
// Empty span if the size fits neither.
std::span<const std::uint8_t> parse_reply(const Frame& reply, std::uint8_t cmd_set,
                                          std::uint8_t cmd_id, std::size_t expected_size);
// How a gimbal lays out its replies (the simulated gimbal can speak either).
enum class ReplyLayout : std::uint8_t { kLegacy, kWithCmdPrefix };
// Encodes a reply to (cmd_set, cmd_id) with `payload` in the given layout.
std::size_t encode_reply(std::span<std::uint8_t> out, std::array<std::uint8_t, 2> seq,
                         std::uint8_t cmd_set, std::uint8_t cmd_id,
                         std::span<const std::uint8_t> payload, ReplyLayout layout);

// ---- commands ---------------------------------------------------------------------------

// Angles in 0.1 degree, time in 0.1 s, rates in 0.1 degree/s, as the protocol counts them.
struct PositionCommand {
  std::int16_t yaw = 0, roll = 0, pitch = 0;
  bool absolute = true;
  bool ignore_yaw = false, ignore_roll = true, ignore_pitch = false;
  std::uint8_t time_for_action = 10;  // 0.1 s
};
std::size_t encode_position_payload(std::span<std::uint8_t> out, const PositionCommand& c);

struct SpeedCommand {
  std::int16_t yaw = 0, roll = 0, pitch = 0;
  bool take_control = true;  // ctrl bit 7; false releases speed control
};
std::size_t encode_speed_payload(std::span<std::uint8_t> out, const SpeedCommand& c);

// Attitude reply: ret, data_type, three angles. Which two of the three angles come last in the
// legacy layout is disputed (PDF: yaw, roll, pitch; ArduPilot's legacy parser: yaw, pitch, roll).
enum class LegacyAngleOrder : std::uint8_t { kYawRollPitch, kYawPitchRoll };
struct AnglesReply {
  std::uint8_t ret = 0xFF;
  std::uint8_t data_type = 0;  // 0 not ready, 1 attitude, 2 joint
  std::int16_t yaw = 0, roll = 0, pitch = 0;
};
inline constexpr std::size_t kAnglesReplySize = 8;
bool decode_angles_reply(std::span<const std::uint8_t> payload, LegacyAngleOrder order, AnglesReply& out);
std::size_t encode_angles_reply(std::span<std::uint8_t> out, const AnglesReply& r, LegacyAngleOrder order);

// ---- transport ----------------------------------------------------------------------------

// Cuts a frame into CAN-sized chunks: calls `emit(std::span<const uint8_t>)` per chunk of <= 8
// bytes. A chunk never carries bytes of two frames.
template <class Emit>
void for_each_can_chunk(std::span<const std::uint8_t> frame, Emit&& emit) {
  for (std::size_t pos = 0; pos < frame.size(); pos += 8)
    emit(frame.subspan(pos, std::min<std::size_t>(8, frame.size() - pos)));
}

// Rebuilds frames from the byte stream of consecutive CAN chunks: hunts for SOF, reads the
// length, collects the frame and checks both CRCs. On a bad frame it resumes the hunt one byte
// after the SOF it tried, so one corrupted chunk costs at most the frames it touched.
class Reassembler {
 public:
  struct Stats {
    std::uint64_t frames = 0;
    std::uint64_t bad_frames = 0;   // CRC failures or impossible lengths
    std::uint64_t skipped_bytes = 0;  // bytes discarded while hunting for SOF
  };

  // Feeds bytes; calls `on_frame(const Frame&)` for every valid frame completed. The Frame's
  // data view is valid only during the call.
  template <class OnFrame>
  void push(std::span<const std::uint8_t> bytes, OnFrame&& on_frame);

  const Stats& stats() const { return stats_; }
  void reset() { size_ = 0; }

 private:
  // Tries to take a frame from the front of the buffer: 1 complete (consumed), 0 needs more
  // bytes, -1 bad frame (one byte dropped).
  template <class OnFrame>
  int take(OnFrame& on_frame);
  void drop_front(std::size_t n);

  std::array<std::uint8_t, kMaxFrame + 8> buf_{};
  std::size_t size_ = 0;
  Stats stats_;
};

// ---- template definitions ---------------------------------------------------------------

template <class OnFrame>
void Reassembler::push(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
  for (std::uint8_t b : bytes) {
    if (size_ == 0 && b != kSof) {
      ++stats_.skipped_bytes;
      continue;
    }
    buf_[size_++] = b;
    while (size_ > 0) {
      const int r = take(on_frame);
      if (r == 0) break;
    }
  }
}

template <class OnFrame>
int Reassembler::take(OnFrame& on_frame) {
  if (buf_[0] != kSof) {
    drop_front(1);
    ++stats_.skipped_bytes;
    return -1;
  }
  if (size_ < 3) return 0;
  const std::size_t length = static_cast<std::size_t>(buf_[1] | ((buf_[2] & 0x03) << 8));
  if (length < kMinFrame) {
    ++stats_.bad_frames;
    drop_front(1);
    return -1;
  }
  if (size_ < length) return 0;
  Frame f;
  if (decode_frame({buf_.data(), length}, f) != FrameError::kNone) {
    ++stats_.bad_frames;
    drop_front(1);
    return -1;
  }
  ++stats_.frames;
  on_frame(static_cast<const Frame&>(f));
  drop_front(length);
  return 1;
}

}  // namespace flyco::hal::dji_rsdk
