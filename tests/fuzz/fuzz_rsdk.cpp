// SPDX-License-Identifier: Apache-2.0
// The DJI R SDK parsers on arbitrary bytes: whole-frame decoding, reply parsing in both
// layouts and angle orders, and the CAN-chunk reassembler fed the input in chunks whose sizes
// the input's first byte chooses.
#include <cstdint>
#include <span>

#include "flyco/hal/dji_rsdk/protocol.hpp"

using namespace flyco::hal::dji_rsdk;

namespace {

void parse_every_way(const Frame& f) {
  for (std::size_t expected : {std::size_t{1}, kAnglesReplySize}) {
    const auto payload = parse_reply(f, kCmdSetGimbal, cmd::kGetAngles, expected);
    AnglesReply r;
    decode_angles_reply(payload, LegacyAngleOrder::kYawRollPitch, r);
    decode_angles_reply(payload, LegacyAngleOrder::kYawPitchRoll, r);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  Frame f;
  if (decode_frame(in, f) == FrameError::kNone) parse_every_way(f);

  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 8;
  Reassembler reassembler;
  for (std::size_t pos = 1; pos < size; pos += chunk) {
    reassembler.push(in.subspan(pos, std::min(chunk, size - pos)), [](const Frame& frame) { parse_every_way(frame); });
  }
  return 0;
}
