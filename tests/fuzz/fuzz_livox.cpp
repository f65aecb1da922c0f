// SPDX-License-Identifier: Apache-2.0
// Every Livox parser on arbitrary bytes: control frames and their key/value lists, discovery
// replies, point and IMU packets, and the driver's whole datagram path (counter tracking, time
// mapping, ring hand-over). Any crash, sanitizer report or leak is a bug.
#include <array>
#include <cstdint>
#include <span>

#include "flyco/hal/livox/mid360_driver.hpp"
#include "flyco/hal/livox/protocol.hpp"

using namespace flyco;
using namespace flyco::hal::livox;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static platform::MonotonicClock clock;
  static Mid360Driver driver(clock, Mid360Config{});
  static std::int64_t arrival_ns = 0;
  const std::span<const std::uint8_t> in(data, size);

  CommandFrame frame;
  if (decode_command(in, frame) == ParseError::kNone) {
    std::size_t total = 0;
    for_each_key_value(frame.data, [&](const KeyValue& kv) { total += kv.value.size(); });
    DiscoveryReply reply;
    decode_discovery_reply(frame.data, reply);
  }

  PacketHeader header;
  std::span<const std::uint8_t> payload;
  if (decode_packet(in, header, payload) == ParseError::kNone) {
    std::array<flyco::hal::LidarPoint, kPointsPerPacket> points{};
    decode_points(header, payload, points);
    decode_imu(payload);
  }

  arrival_ns += 480'000;
  driver.handle_datagram(in, platform::Nanos{arrival_ns});
  flyco::hal::LidarPacket packet;
  while (driver.read_packet(packet)) {
  }
  flyco::hal::ImuSample imu;
  while (driver.read_imu(imu)) {
  }
  return 0;
}
