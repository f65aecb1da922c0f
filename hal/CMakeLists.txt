# SPDX-License-Identifier: Apache-2.0
# hal: one small interface per device role (include/flyco/hal/) and their back ends, each a
# library of its own so an app links only what it composes (DESIGN.md section 2).
flyco_library(hal
  SOURCES src/checksums.cpp src/udp_socket.cpp
  DEPS flyco::platform
  PRIVATE_DEPS flyco_boost_headers)

flyco_hal_backend(livox
  SOURCES livox/src/protocol.cpp livox/src/packet_tracking.cpp livox/src/mid360_driver.cpp
  INCLUDE livox/include
  DEPS flyco::hal)

flyco_hal_backend(sim
  SOURCES sim/src/livox_emulator.cpp
  INCLUDE sim/include
  DEPS flyco::hal_livox)
