// SPDX-License-Identifier: Apache-2.0
#pragma once
// A 4G link in user space, between an onboard and a ground DDS participant on one host (the
// kernel here has no netem). It relays their UDP datagrams and imposes, per direction, a
// bandwidth (serialisation delay and a tail-drop queue), a one-way latency with jitter, random
// loss, and outages on command.
//
// How it gets in the path: each end lists the emulator's "face" ports as its peer, and the
// emulator rewrites the unicast locators that DDSI discovery messages carry (kind UDPv4, the
// participant's real port, 127.0.0.1) to its own faces before forwarding. Both ends then
// believe the other lives at the faces, and every datagram, discovery and data, crosses the
// emulated link. DDS reliability (acknowledgements, retransmission of lost fragments) is thus
// exercised for real.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>

#include "flyco/platform/status.hpp"

namespace flyco::fakes {

struct LinkDirectionProfile {
  double bandwidth_bps = 5e6;
  double latency_ms = 40;   // one way (half the round-trip time)
  double jitter_ms = 5;     // standard deviation, added to the latency, order kept
  double loss = 0;          // probability a datagram is dropped
  std::size_t queue_bytes = 256 * 1024;  // a datagram that finds the queue fuller is dropped
};

struct CellularLinkConfig {
  std::uint32_t domain_id = 0;
  int onboard_participant_index = 0;
  int ground_participant_index = 1;
  LinkDirectionProfile uplink;    // onboard -> ground
  LinkDirectionProfile downlink{20e6, 40, 5, 0, 256 * 1024};
  std::uint32_t seed = 1;
};

struct LinkDirectionStats {
  std::uint64_t delivered = 0, delivered_bytes = 0;
  std::uint64_t lost = 0, dropped_outage = 0, dropped_queue = 0;
};

// Rewrites every UDPv4 locator in `datagram` that names 127.0.0.1:`from` to 127.0.0.1:`to`
// (both byte orders, as a DDSI parameter list may be either); returns how many.
int rewrite_locator_port(std::span<std::uint8_t> datagram, std::uint16_t from, std::uint16_t to);

class CellularLinkEmulator {
 public:
  CellularLinkEmulator();
  ~CellularLinkEmulator();
  CellularLinkEmulator(const CellularLinkEmulator&) = delete;
  CellularLinkEmulator& operator=(const CellularLinkEmulator&) = delete;

  // Binds the faces (ephemeral ports on 127.0.0.1) and starts the relay thread.
  platform::Status start(const CellularLinkConfig& config);
  void stop();

  // The peer address each end lists ("127.0.0.1:port"): its discovery goes to the other end's face.
  std::string peer_for_onboard() const;
  std::string peer_for_ground() const;

  // Drops everything in both directions while on (a dead link, a tunnel, a carrier outage).
  void set_outage(bool on) { outage_.store(on); }
  void set_profiles(const LinkDirectionProfile& up, const LinkDirectionProfile& down);

  LinkDirectionStats uplink_stats() const;
  LinkDirectionStats downlink_stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> outage_{false};
};

}  // namespace flyco::fakes
