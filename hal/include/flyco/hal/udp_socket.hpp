// SPDX-License-Identifier: Apache-2.0
#pragma once
// A small IPv4 UDP socket for the Livox driver and the simulated sensor: non-blocking, with a
// poll-based wait so a driver thread can sleep until data arrives.
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "flyco/platform/clock.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::hal {

struct Ipv4Endpoint {
  std::array<std::uint8_t, 4> ip{0, 0, 0, 0};  // ip[0] is the first octet
  std::uint16_t port = 0;
  bool operator==(const Ipv4Endpoint&) const = default;
  std::string to_string() const;
};

// Parses "a.b.c.d"; false if malformed.
bool parse_ipv4(const std::string& text, std::array<std::uint8_t, 4>& out);

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket() { close(); }
  UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // Binds to `local` (ip 0.0.0.0 = any interface). `receive_buffer` > 0 asks for that many bytes
  // of kernel receive buffer, past net.core.rmem_max where the process is privileged.
  platform::Status open(const Ipv4Endpoint& local, int receive_buffer = 0, bool broadcast = false);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  // Non-blocking; false if the datagram could not be sent.
  bool send_to(const Ipv4Endpoint& to, std::span<const std::uint8_t> bytes);
  // Non-blocking; returns the datagram's size (0 when none is pending, -1 on error). A datagram
  // longer than `buffer` is reported with its full size (MSG_TRUNC), so callers can count it.
  long receive(std::span<std::uint8_t> buffer, Ipv4Endpoint* from = nullptr);

  // The receive buffer the kernel granted, in the caller's bytes (0 when closed).
  int receive_buffer_bytes() const;
  // Local port actually bound (useful after binding port 0).
  std::uint16_t local_port() const;

 private:
  int fd_ = -1;
};

// Waits until any of `sockets` is readable or `timeout` passes; returns the readable mask
// (bit i for sockets[i]), 0 on timeout.
std::uint32_t wait_readable(std::span<const UdpSocket* const> sockets, platform::Nanos timeout);

}  // namespace flyco::hal
