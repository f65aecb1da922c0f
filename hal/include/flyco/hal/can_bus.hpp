// SPDX-License-Identifier: Apache-2.0
#pragma once
// A CAN bus (classic and FD). Back ends: SocketCAN on the drone, an in-memory or socketpair
// transport in tests and the simulator.
#include <array>
#include <cstdint>
#include <span>

#include "flyco/platform/clock.hpp"
#include "flyco/platform/status.hpp"

namespace flyco::hal {

struct CanFrame {
  std::uint32_t id = 0;      // 11-bit standard or 29-bit extended identifier
  bool extended = false;
  bool fd = false;           // CAN FD frame (up to 64 data bytes)
  std::uint8_t length = 0;   // data bytes
  std::array<std::uint8_t, 64> data{};
};

// Accept a frame when (frame.id & mask) == (id & mask), like SocketCAN's can_filter.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

enum class CanErrorState : std::uint8_t { kActive, kWarning, kPassive, kBusOff };

class CanBus {
 public:
  virtual ~CanBus() = default;

  // Boot thread.
  virtual platform::Status open() = 0;
  virtual void close() = 0;
  // Boot thread, before traffic; an empty list accepts everything.
  virtual platform::Status set_filters(std::span<const CanFilter> filters) = 0;

  // Driver thread: queues one frame, never blocks (fails when the queue is full or the bus is
  // off).
  virtual platform::Status send(const CanFrame& frame) = 0;
  // Driver thread: waits up to `timeout` for a frame that passes the filters; false on timeout
  // or a closed bus.
  virtual bool receive(CanFrame& frame, platform::Nanos timeout) = 0;

  // Any thread.
  virtual CanErrorState error_state() const = 0;
};

}  // namespace flyco::hal
