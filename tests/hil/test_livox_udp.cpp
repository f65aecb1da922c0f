// SPDX-License-Identifier: Apache-2.0
// The real Mid-360 driver against the simulated sensor over loopback UDP: bring-up handshake,
// a full-rate stream with zero loss, and injected loss, corruption, truncation and garbage that
// must be counted exactly.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "flyco/hal/livox/mid360_driver.hpp"
#include "flyco/hal/sim/livox_emulator.hpp"

namespace flyco {
namespace {

using namespace std::chrono_literals;
using hal::livox::Mid360Config;
using hal::livox::Mid360Driver;
using hal::sim::LivoxEmulator;
using hal::sim::LivoxEmulatorConfig;
using hal::LidarPoint;

// ctest runs test cases as parallel processes: give each its own block of ports.
hal::livox::Ports test_ports() {
  return hal::livox::consecutive_ports(static_cast<std::uint16_t>(20000 + (getpid() % 2000) * 16));
}

class LivoxUdp : public ::testing::Test {
 protected:
  LivoxUdp() : ports_(test_ports()), emulator_(emulator_config()), driver_(clock_, driver_config()) {}

  LivoxEmulatorConfig emulator_config() const {
    LivoxEmulatorConfig c;
    c.ports = ports_;
    return c;
  }
  Mid360Config driver_config() const {
    Mid360Config c;
    c.lidar_ip = {127, 0, 0, 1};
    c.host_ip = {127, 0, 0, 1};
    c.ports = ports_;
    c.host_discovery_port = static_cast<std::uint16_t>(ports_.lidar_discovery + 9);
    return c;
  }

  // Starts the driver while the emulator answers on another thread.
  void bring_up() {
    ASSERT_TRUE(emulator_.open());
    std::atomic<bool> done{false};
    std::thread sensor([&] {
      while (!done) {
        emulator_.service_commands();
        std::this_thread::sleep_for(1ms);
      }
    });
    const platform::Status s = driver_.start();
    done = true;
    sensor.join();
    ASSERT_TRUE(s) << s.message();
    ASSERT_TRUE(emulator_.sampling());
  }

  // One packet of 96 points on a 10 m sphere, like a slice of the Mid-360's pattern.
  static std::array<LidarPoint, 96> ring(std::uint64_t k) {
    std::array<LidarPoint, 96> pts{};
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double az = 0.0173 * double(k * 96 + i);
      const double el = (-7.0 + 59.0 * double(i) / 95.0) * M_PI / 180.0;
      pts[i].x = float(10 * std::cos(el) * std::cos(az));
      pts[i].y = float(10 * std::cos(el) * std::sin(az));
      pts[i].z = float(10 * std::sin(el));
      pts[i].reflectivity = 100;
    }
    return pts;
  }

  platform::MonotonicClock clock_;
  hal::livox::Ports ports_;
  LivoxEmulator emulator_;
  Mid360Driver driver_;
};

TEST_F(LivoxUdp, BringUpConfiguresTheSensor) {
  bring_up();
  EXPECT_STREQ(driver_.serial().data(), "FLYCOSIM0000001");
  EXPECT_EQ(emulator_.point_format(), hal::livox::DataType::kCartesianHigh);
  EXPECT_GE(emulator_.stats().commands, 2U);
}

TEST_F(LivoxUdp, StartFailsClearlyWhenNoSensorAnswers) {
  Mid360Config c = driver_config();
  c.command_timeout = 20ms;
  c.command_attempts = 2;
  Mid360Driver lonely(clock_, c);
  const platform::Status s = lonely.start();
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("no answer"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("discovery"), std::string::npos) << s.message();
}

// A stock kernel caps SO_RCVBUF at net.core.rmem_max (208 KiB): about 70 ms of full-rate points,
// which a busy 2-core host outlasts (CI lost 114 packets that way). Root passes the cap.
TEST(UdpSocket, AskedReceiveBufferIsGrantedPastTheKernelCapWhenPrivileged) {
  constexpr int kAsked = 4 << 20;
  hal::UdpSocket socket;
  ASSERT_TRUE(socket.open({{127, 0, 0, 1}, 0}, kAsked));
  if (geteuid() != 0) GTEST_SKIP() << "needs CAP_NET_ADMIN (run as root) to pass net.core.rmem_max";
  EXPECT_GE(socket.receive_buffer_bytes(), kAsked);
  hal::UdpSocket unsized;
  ASSERT_TRUE(unsized.open({{127, 0, 0, 1}, 0}));
  EXPECT_GT(unsized.receive_buffer_bytes(), 0);
  EXPECT_LT(unsized.receive_buffer_bytes(), kAsked);
}

// 200,000 points/s = 2083.3 packets/s of 96 points, paced in real time for one second, plus the
// IMU at 200 Hz; the driver thread services the sockets while a consumer drains the ring.
TEST_F(LivoxUdp, FullRateStreamArrivesWithoutLoss) {
  // The kernel's buffer is what carries the stream over the driver thread's stalls on a loaded
  // host; without a whole second of it, loss here would measure the host, not the driver.
  hal::UdpSocket probe;
  ASSERT_TRUE(probe.open({{127, 0, 0, 1}, 0}, driver_config().receive_buffer_bytes));
  if (probe.receive_buffer_bytes() < driver_config().receive_buffer_bytes)
    GTEST_SKIP() << "the kernel granted " << probe.receive_buffer_bytes() << " of "
                 << driver_config().receive_buffer_bytes
                 << " bytes of receive buffer: run as root or raise net.core.rmem_max";
  bring_up();
  constexpr int kPackets = 2084;
  constexpr int kImu = 200;
  std::atomic<bool> stop{false};
  std::uint64_t consumed = 0;
  std::uint64_t imu_consumed = 0;
  std::thread driver_thread([&] {
    hal::LidarPacket p;
    hal::ImuSample s;
    while (!stop) {
      driver_.service(5ms);
      while (driver_.read_packet(p)) {
        EXPECT_EQ(p.count, 96);
        EXPECT_EQ(p.sequence, consumed);
        ++consumed;
      }
      while (driver_.read_imu(s)) ++imu_consumed;
    }
  });
  const auto start = std::chrono::steady_clock::now();
  int imu_sent = 0;
  for (int k = 0; k < kPackets; ++k) {
    // Release packet k at k / 2083.3 s (bursts of a few, as the OS timer allows).
    std::this_thread::sleep_until(start + std::chrono::microseconds(k * 480));
    const auto pts = ring(static_cast<std::uint64_t>(k));
    ASSERT_TRUE(emulator_.send_points(pts, std::uint64_t(k) * 480'000, 480'000));
    if (k * kImu / kPackets >= imu_sent) {
      ASSERT_TRUE(emulator_.send_imu({{0, 0, 0.1F}, {0, 0, 1.0F}}, std::uint64_t(k) * 480'000));
      ++imu_sent;
    }
  }
  std::this_thread::sleep_for(100ms);
  stop = true;
  driver_thread.join();
  const hal::LidarCounters c = driver_.counters();
  EXPECT_EQ(c.packets, std::uint64_t{kPackets});
  EXPECT_EQ(c.points, std::uint64_t{kPackets} * 96);
  EXPECT_EQ(c.lost, 0U);
  EXPECT_EQ(c.reordered, 0U);
  EXPECT_EQ(c.crc_errors + c.malformed + c.unknown + c.ring_full, 0U);
  EXPECT_EQ(consumed, std::uint64_t{kPackets});
  EXPECT_EQ(imu_consumed, std::uint64_t(imu_sent));
  EXPECT_EQ(driver_.imu_counters().samples, std::uint64_t(imu_sent));
}

TEST_F(LivoxUdp, InjectedFaultsAreCountedExactly) {
  bring_up();
  auto send = [&](int n) {
    for (int i = 0; i < n; ++i) ASSERT_TRUE(emulator_.send_points(ring(0), 0, 480'000));
  };
  auto drain = [&] {
    hal::LidarPacket p;
    for (int i = 0; i < 50; ++i) {
      driver_.service(2ms);
      while (driver_.read_packet(p)) {
      }
    }
  };
  send(10);
  emulator_.skip_counters(7);  // 7 packets "lost" on the wire
  send(10);
  emulator_.corrupt_next(3);   // CRC failures
  send(3);
  emulator_.truncate_next(2);  // truncated datagrams
  send(2);
  const std::uint8_t garbage[] = {0xde, 0xad, 0xbe, 0xef};
  emulator_.send_garbage(garbage);
  send(5);
  drain();
  const hal::LidarCounters c = driver_.counters();
  EXPECT_EQ(c.packets, 25U);
  // Corrupted and truncated packets used counter values too: 7 + 3 + 2 missing.
  EXPECT_EQ(c.lost, 12U);
  EXPECT_EQ(c.crc_errors, 3U);
  EXPECT_EQ(c.malformed, 3U);  // 2 truncated + 1 garbage
  EXPECT_EQ(c.unknown, 0U);
}

}  // namespace
}  // namespace flyco
