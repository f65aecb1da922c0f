// SPDX-License-Identifier: Apache-2.0
#pragma once
// CanBus back ends on Linux file descriptors that carry struct can_frame / canfd_frame
// datagrams (<linux/can.h>):
// - SocketCanBus: a real CAN_RAW socket on an interface (can0 on the Jetson): classic and FD
//   frames, kernel filters, error frames for the error state.
// - SocketpairCanBus: two connected endpoints over an AF_UNIX SOCK_SEQPACKET socketpair,
//   carrying the very same frame structs, for tests and the simulator (this machine's kernel
//   has no AF_CAN). Filters are applied in software; error frames can be injected.
#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "flyco/hal/can_bus.hpp"

namespace flyco::hal::socketcan {

// What both back ends share: framing, the receive loop, error-frame handling.
class LinuxCanBus : public CanBus {
 public:
  ~LinuxCanBus() override { close(); }
  void close() override;
  platform::Status send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, platform::Nanos timeout) override;
  CanErrorState error_state() const override { return state_.load(std::memory_order_acquire); }

  std::uint64_t error_frames() const { return error_frames_.load(std::memory_order_relaxed); }

 protected:
  explicit LinuxCanBus(bool software_filters) : software_filters_(software_filters) {}
  void adopt(int fd, bool fd_frames) {
    fd_ = fd;
    fd_frames_ = fd_frames;
  }
  bool passes(const CanFrame& f) const;

  int fd_ = -1;
  bool fd_frames_ = false;
  const bool software_filters_;
  std::vector<CanFilter> filters_;
  std::atomic<CanErrorState> state_{CanErrorState::kActive};
  std::atomic<std::uint64_t> error_frames_{0};
};

struct SocketCanConfig {
  std::string interface = "can0";
  bool fd = false;  // DJI R SDK is classic CAN at 1 Mbit/s
};

class SocketCanBus final : public LinuxCanBus {
 public:
  explicit SocketCanBus(SocketCanConfig config) : LinuxCanBus(false), config_(std::move(config)) {}
  platform::Status open() override;
  platform::Status set_filters(std::span<const CanFilter> filters) override;

 private:
  SocketCanConfig config_;
};

class SocketpairCanBus final : public LinuxCanBus {
 public:
  // Two connected endpoints: what one sends, the other receives.
  static std::pair<std::unique_ptr<SocketpairCanBus>, std::unique_ptr<SocketpairCanBus>> make_pair();

  platform::Status open() override;  // no-op: make_pair() opened it
  platform::Status set_filters(std::span<const CanFilter> filters) override;

  // Sends an error frame to the peer as the kernel would (e.g. bus-off).
  platform::Status inject_error(CanErrorState state);

 private:
  SocketpairCanBus() : LinuxCanBus(true) {}
};

}  // namespace flyco::hal::socketcan
