// SPDX-License-Identifier: Apache-2.0
#include "flyco/hal/socketcan/linux_can_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace flyco::hal::socketcan {
namespace {

std::size_t to_linux(const CanFrame& f, canfd_frame& out) {
  std::memset(&out, 0, sizeof out);
  out.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  out.len = f.length;
  std::memcpy(out.data, f.data.data(), f.length);
  return f.fd ? CANFD_MTU : CAN_MTU;
}

CanErrorState state_from_error_frame(const canfd_frame& e, CanErrorState current) {
  if (e.can_id & CAN_ERR_BUSOFF) return CanErrorState::kBusOff;
  if (e.can_id & CAN_ERR_RESTARTED) return CanErrorState::kActive;
  if (e.can_id & CAN_ERR_CRTL) {
    const std::uint8_t c = e.data[1];
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) return CanErrorState::kPassive;
    if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) return CanErrorState::kWarning;
#ifdef CAN_ERR_CRTL_ACTIVE
    if (c & CAN_ERR_CRTL_ACTIVE) return CanErrorState::kActive;
#endif
  }
  return current;
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

void LinuxCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool LinuxCanBus::passes(const CanFrame& f) const {
  if (!software_filters_ || filters_.empty()) return true;
  for (const auto& flt : filters_)
    if ((f.id & flt.mask) == (flt.id & flt.mask)) return true;
  return false;
}

platform::Status LinuxCanBus::send(const CanFrame& frame) {
  if (fd_ < 0) return platform::Status::error("CAN: bus not open");
  if (error_state() == CanErrorState::kBusOff) return platform::Status::error("CAN: bus off");
  if (frame.length > (frame.fd ? 64 : 8))
    return platform::Status::error("CAN: " + std::to_string(frame.length) + " data bytes do not fit a " +
                                   (frame.fd ? "CAN FD" : "classic CAN") + " frame");
  if (frame.fd && !fd_frames_) return platform::Status::error("CAN: FD frame on a classic-CAN bus");
  canfd_frame raw;
  const std::size_t size = to_linux(frame, raw);
  const ssize_t n = ::send(fd_, &raw, size, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(size)) return platform::Status::ok();
  if (n < 0 && (errno == EAGAIN || errno == ENOBUFS))
    return platform::Status::error("CAN: transmit queue full");
  return platform::Status::error("CAN: send failed: " + errno_text());
}

bool LinuxCanBus::receive(CanFrame& frame, platform::Nanos timeout) {
  if (fd_ < 0) return false;
  const platform::Nanos deadline =
      platform::Nanos{std::chrono::steady_clock::now().time_since_epoch()} + timeout;
  for (;;) {
    const platform::Nanos left = deadline - platform::Nanos{std::chrono::steady_clock::now().time_since_epoch()};
    pollfd p{fd_, POLLIN, 0};
    timespec ts{};
    const auto ns = std::max<std::int64_t>(left.count(), 0);
    ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r <= 0) return false;
    if (p.revents & (POLLHUP | POLLERR)) return false;
    canfd_frame raw{};
    const ssize_t n = ::recv(fd_, &raw, sizeof raw, MSG_DONTWAIT);
    if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
      if (n == 0) return false;  // peer closed
      continue;                  // not a CAN frame: ignore
    }
    if (raw.can_id & CAN_ERR_FLAG) {
      error_frames_.fetch_add(1, std::memory_order_relaxed);
      state_.store(state_from_error_frame(raw, state_.load()), std::memory_order_release);
      continue;
    }
    frame.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
    frame.id = frame.extended ? (raw.can_id & CAN_EFF_MASK) : (raw.can_id & CAN_SFF_MASK);
    frame.fd = n == static_cast<ssize_t>(CANFD_MTU);
    frame.length = std::min<std::uint8_t>(raw.len, frame.fd ? 64 : 8);
    std::memcpy(frame.data.data(), raw.data, frame.length);
    if (!passes(frame)) continue;
    return true;
  }
}

platform::Status SocketCanBus::open() {
  close();
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT)
      return platform::Status::error("SocketCAN " + config_.interface +
                                     ": this kernel has no AF_CAN support (load can and can_raw: "
                                     "modprobe can can_raw)");
    return platform::Status::error("SocketCAN " + config_.interface + ": socket: " + errno_text());
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, config_.interface.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    return platform::Status::error("SocketCAN: no interface '" + config_.interface + "': " + why +
                                   " (ip link set " + config_.interface + " type can bitrate 1000000; ip link set " +
                                   config_.interface + " up)");
  }
  if (config_.fd) {
    const int on = 1;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      ::close(fd);
      return platform::Status::error("SocketCAN " + config_.interface + ": CAN FD not supported: " + errno_text());
    }
  }
  const can_err_mask_t errors = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string why = errno_text();
    ::close(fd);
    return platform::Status::error("SocketCAN " + config_.interface + ": bind: " + why);
  }
  adopt(fd, config_.fd);
  return platform::Status::ok();
}

platform::Status SocketCanBus::set_filters(std::span<const CanFilter> filters) {
  if (fd_ < 0) return platform::Status::error("SocketCAN: set_filters before open");
  std::vector<can_filter> raw;
  for (const auto& f : filters) raw.push_back({f.id, f.mask});
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw.empty() ? nullptr : raw.data(),
                 static_cast<socklen_t>(raw.size() * sizeof(can_filter))) != 0)
    return platform::Status::error("SocketCAN: CAN_RAW_FILTER: " + errno_text());
  filters_.assign(filters.begin(), filters.end());
  return platform::Status::ok();
}

std::pair<std::unique_ptr<SocketpairCanBus>, std::unique_ptr<SocketpairCanBus>> SocketpairCanBus::make_pair() {
  int fds[2];
  std::unique_ptr<SocketpairCanBus> a(new SocketpairCanBus());
  std::unique_ptr<SocketpairCanBus> b(new SocketpairCanBus());
  if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) == 0) {
    a->adopt(fds[0], true);
    b->adopt(fds[1], true);
  }
  return {std::move(a), std::move(b)};
}

platform::Status SocketpairCanBus::open() {
  return fd_ >= 0 ? platform::Status::ok() : platform::Status::error("CAN socketpair: not connected");
}

platform::Status SocketpairCanBus::set_filters(std::span<const CanFilter> filters) {
  filters_.assign(filters.begin(), filters.end());
  return platform::Status::ok();
}

platform::Status SocketpairCanBus::inject_error(CanErrorState state) {
  canfd_frame raw{};
  raw.can_id = CAN_ERR_FLAG;
  raw.len = CAN_ERR_DLC;
  switch (state) {
    case CanErrorState::kBusOff: raw.can_id |= CAN_ERR_BUSOFF; break;
    case CanErrorState::kPassive:
      raw.can_id |= CAN_ERR_CRTL;
      raw.data[1] = CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE;
      break;
    case CanErrorState::kWarning:
      raw.can_id |= CAN_ERR_CRTL;
      raw.data[1] = CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING;
      break;
    case CanErrorState::kActive: raw.can_id |= CAN_ERR_RESTARTED; break;
  }
  if (::send(fd_, &raw, CAN_MTU, MSG_DONTWAIT) != static_cast<ssize_t>(CAN_MTU))
    return platform::Status::error("CAN socketpair: cannot inject error frame: " + errno_text());
  return platform::Status::ok();
}

}  // namespace flyco::hal::socketcan
