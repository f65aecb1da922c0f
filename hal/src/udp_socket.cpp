// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/udp_socket.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace flyco::hal {
namespace {

sockaddr_in to_sockaddr(const Ipv4Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  std::memcpy(&a.sin_addr.s_addr, e.ip.data(), 4);  // network order is the octet order
  return a;
}

}  // namespace

std::string Ipv4Endpoint::to_string() const {
  return std::to_string(ip[0]) + "." + std::to_string(ip[1]) + "." + std::to_string(ip[2]) + "." +
         std::to_string(ip[3]) + ":" + std::to_string(port);
}

bool parse_ipv4(const std::string& text, std::array<std::uint8_t, 4>& out) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  std::memcpy(out.data(), &a.s_addr, 4);
  return true;
}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

platform::Status UdpSocket::open(const Ipv4Endpoint& local, int receive_buffer, bool broadcast) {
  close();
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return platform::Status::error(std::string("socket(AF_INET, SOCK_DGRAM): ") + std::strerror(errno));
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (broadcast) setsockopt(fd_, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
  if (receive_buffer > 0) {
    // SO_RCVBUF is capped at net.core.rmem_max (208 KiB on a stock kernel, about 90 ms of the
    // Mid-360's point stream); SO_RCVBUFFORCE passes the cap when the process has CAP_NET_ADMIN,
    // as the onboard service and CI (root) do. Without it, take what SO_RCVBUF grants: the
    // caller reads the size back with receive_buffer_bytes() and says so.
    if (setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &receive_buffer, sizeof receive_buffer) != 0)
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
  }
  const sockaddr_in a = to_sockaddr(local);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    close();
    return platform::Status::error("bind UDP " + local.to_string() + ": " + std::strerror(err));
  }
  return platform::Status::ok();
}

void UdpSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool UdpSocket::send_to(const Ipv4Endpoint& to, std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) return false;
  const sockaddr_in a = to_sockaddr(to);
  const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&a), sizeof a);
  return n == static_cast<ssize_t>(bytes.size());
}

long UdpSocket::receive(std::span<std::uint8_t> buffer, Ipv4Endpoint* from) {
  if (fd_ < 0) return -1;
  sockaddr_in a{};
  socklen_t len = sizeof a;
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&a), &len);
  if (n < 0) return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? 0 : -1;
  if (from != nullptr) {
    std::memcpy(from->ip.data(), &a.sin_addr.s_addr, 4);
    from->port = ntohs(a.sin_port);
  }
  // A zero-length datagram is legal UDP but never valid here; report it as one byte of garbage
  // so the caller counts it instead of mistaking it for "nothing pending".
  return n == 0 ? 1 : static_cast<long>(n);
}

std::uint16_t UdpSocket::local_port() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (fd_ < 0 || getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

int UdpSocket::receive_buffer_bytes() const {
  int granted = 0;
  socklen_t len = sizeof granted;
  if (fd_ < 0 || getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &granted, &len) != 0) return 0;
  // Linux reports twice the size asked for (the other half is its bookkeeping; socket(7)).
  return granted / 2;
}

std::uint32_t wait_readable(std::span<const UdpSocket* const> sockets, platform::Nanos timeout) {
  pollfd fds[32];
  const std::size_t n = std::min<std::size_t>(sockets.size(), 32);
  for (std::size_t i = 0; i < n; ++i) fds[i] = pollfd{sockets[i]->fd(), POLLIN, 0};
  timespec ts{};
  const auto ns = timeout.count() < 0 ? 0 : timeout.count();
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  if (ppoll(fds, n, &ts, nullptr) <= 0) return 0;
  std::uint32_t mask = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (fds[i].revents & (POLLIN | POLLERR)) mask |= 1U << i;
  return mask;
}

}  // namespace flyco::hal
