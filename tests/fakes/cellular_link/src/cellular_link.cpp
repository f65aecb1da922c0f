// SPDX-License-Identifier: Apache-2.0
#include "flyco/fakes/cellular_link.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <deque>
#include <random>
#include <vector>

#include "flyco/hal/udp_socket.hpp"
#include "flyco/platform/dds/dds_link.hpp"

namespace flyco::fakes {

namespace {

using Clock = std::chrono::steady_clock;

void put_u32(std::uint8_t* p, std::uint32_t v, bool big_endian) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (big_endian ? 24 - 8 * i : 8 * i));
}

}  // namespace

int rewrite_locator_port(std::span<std::uint8_t> d, std::uint16_t from, std::uint16_t to) {
  // Locator_t: int32 kind (1 = UDPv4), uint32 port, octet[16] address (IPv4 in the last four).
  static constexpr std::uint8_t kLoopback[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 127, 0, 0, 1};
  int rewritten = 0;
  for (bool big : {false, true}) {
    std::uint8_t kind[4], port[4];
    put_u32(kind, 1, big);
    put_u32(port, from, big);
    for (std::size_t i = 0; i + 24 <= d.size(); ++i) {
      if (std::memcmp(&d[i], kind, 4) == 0 && std::memcmp(&d[i + 4], port, 4) == 0 &&
          std::memcmp(&d[i + 8], kLoopback, 16) == 0) {
        put_u32(&d[i + 4], to, big);
        ++rewritten;
        i += 23;
      }
    }
  }
  return rewritten;
}

struct CellularLinkEmulator::Impl {
  struct Datagram {
    Clock::time_point deliver_at;
    int face = 0;  // the face that forwards it
    std::vector<std::uint8_t> bytes;
  };
  struct Direction {
    LinkDirectionProfile profile;
    LinkDirectionStats stats;
    std::deque<Datagram> queue;
    Clock::time_point link_free_at{};
    Clock::time_point last_delivery{};
  };
  // Faces 0, 1 stand for the ground (discovery, data) towards the onboard end; 2, 3 for the
  // onboard end towards the ground.
  std::array<hal::UdpSocket, 4> faces;
  std::array<std::uint16_t, 4> real_port{};  // where each face forwards to
  std::array<std::uint16_t, 4> face_port{};
  Direction up, down;
  std::mutex mutex;  // profiles and stats, read by the test thread
  std::mt19937 rng;
  std::thread thread;
  std::atomic<bool> running{false};

  void receive(int face, Clock::time_point now, bool outage) {
    std::array<std::uint8_t, 65536> buf;
    for (;;) {
      const long n = faces[std::size_t(face)].receive(buf);
      if (n <= 0) return;
      const bool uplink = face < 2;  // the onboard end sends to the ground's faces
      Direction& dir = uplink ? up : down;
      std::lock_guard lock(mutex);
      if (outage) {
        ++dir.stats.dropped_outage;
        continue;
      }
      if (std::uniform_real_distribution<double>(0, 1)(rng) < dir.profile.loss) {
        ++dir.stats.lost;
        continue;
      }
      const double bps = std::max(1e3, dir.profile.bandwidth_bps);
      const double backlog_s = std::max(0.0, std::chrono::duration<double>(dir.link_free_at - now).count());
      if (backlog_s * bps / 8 + double(n) > double(dir.profile.queue_bytes)) {
        ++dir.stats.dropped_queue;
        continue;
      }
      Datagram d;
      d.face = face;
      d.bytes.assign(buf.begin(), buf.begin() + n);
      // The sender's real ports become the faces that stand for it on the other side.
      const int first_own = uplink ? 2 : 0;
      for (int k = 0; k < 2; ++k) {
        rewrite_locator_port(d.bytes, real_port[std::size_t(first_own + k)], face_port[std::size_t(first_own + k)]);
      }
      const auto start = std::max(now, dir.link_free_at);
      dir.link_free_at = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(double(n) * 8 / bps));
      const double delay_ms =
          std::max(0.0, std::normal_distribution<double>(dir.profile.latency_ms, dir.profile.jitter_ms)(rng));
      d.deliver_at = std::max(dir.link_free_at + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double, std::milli>(delay_ms)),
                              dir.last_delivery);
      dir.last_delivery = d.deliver_at;
      dir.queue.push_back(std::move(d));
    }
  }

  Clock::time_point deliver(Direction& dir, Clock::time_point now, bool outage) {
    std::lock_guard lock(mutex);
    while (!dir.queue.empty() && dir.queue.front().deliver_at <= now) {
      Datagram& d = dir.queue.front();
      if (outage) {
        ++dir.stats.dropped_outage;
      } else {
        faces[std::size_t(d.face)].send_to({{127, 0, 0, 1}, real_port[std::size_t(d.face)]}, d.bytes);
        ++dir.stats.delivered;
        dir.stats.delivered_bytes += d.bytes.size();
      }
      dir.queue.pop_front();
    }
    return dir.queue.empty() ? now + std::chrono::milliseconds(20) : dir.queue.front().deliver_at;
  }

  void run(const std::atomic<bool>& outage) {
    while (running.load()) {
      const auto now = Clock::now();
      const bool cut = outage.load();
      const auto next = std::min(deliver(up, now, cut), deliver(down, now, cut));
      const auto wait = std::clamp(next - Clock::now(), Clock::duration::zero(), Clock::duration(std::chrono::milliseconds(20)));
      const hal::UdpSocket* socks[4] = {&faces[0], &faces[1], &faces[2], &faces[3]};
      const std::uint32_t ready = hal::wait_readable(socks, std::chrono::duration_cast<platform::Nanos>(wait));
      const auto after = Clock::now();
      for (int f = 0; f < 4; ++f) {
        if ((ready & (1U << f)) != 0) receive(f, after, outage.load());
      }
    }
  }
};

CellularLinkEmulator::CellularLinkEmulator() : impl_(std::make_unique<Impl>()) {}
CellularLinkEmulator::~CellularLinkEmulator() { stop(); }

platform::Status CellularLinkEmulator::start(const CellularLinkConfig& c) {
  stop();
  impl_->up = {};
  impl_->down = {};
  impl_->up.profile = c.uplink;
  impl_->down.profile = c.downlink;
  impl_->rng.seed(c.seed);
  using platform::dds::data_port;
  using platform::dds::discovery_port;
  impl_->real_port = {discovery_port(c.domain_id, c.ground_participant_index), data_port(c.domain_id, c.ground_participant_index),
                      discovery_port(c.domain_id, c.onboard_participant_index), data_port(c.domain_id, c.onboard_participant_index)};
  for (std::size_t f = 0; f < 4; ++f) {
    if (auto s = impl_->faces[f].open({{127, 0, 0, 1}, 0}, 4 << 20); !s.is_ok()) {
      return platform::Status::error("cellular link emulator: binding a face: " + s.message());
    }
    impl_->face_port[f] = impl_->faces[f].local_port();
  }
  impl_->running.store(true);
  impl_->thread = std::thread([this] { impl_->run(outage_); });
  return platform::Status::ok();
}

void CellularLinkEmulator::stop() {
  if (!impl_->running.exchange(false)) return;
  impl_->thread.join();
  for (auto& f : impl_->faces) f.close();
}

std::string CellularLinkEmulator::peer_for_onboard() const { return "127.0.0.1:" + std::to_string(impl_->face_port[0]); }
std::string CellularLinkEmulator::peer_for_ground() const { return "127.0.0.1:" + std::to_string(impl_->face_port[2]); }

void CellularLinkEmulator::set_profiles(const LinkDirectionProfile& up, const LinkDirectionProfile& down) {
  std::lock_guard lock(impl_->mutex);
  impl_->up.profile = up;
  impl_->down.profile = down;
}

LinkDirectionStats CellularLinkEmulator::uplink_stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->up.stats;
}
LinkDirectionStats CellularLinkEmulator::downlink_stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->down.stats;
}

}  // namespace flyco::fakes
