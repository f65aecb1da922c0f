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

flyco_hal_backend(dji_rsdk
  SOURCES dji_rsdk/src/protocol.cpp dji_rsdk/src/rsdk_gimbal.cpp
  INCLUDE dji_rsdk/include
  DEPS flyco::hal)

flyco_hal_backend(socketcan
  SOURCES socketcan/src/linux_can_bus.cpp
  INCLUDE socketcan/include
  DEPS flyco::hal)

flyco_hal_backend(sim
  SOURCES sim/src/livox_emulator.cpp sim/src/rsdk_gimbal_sim.cpp
  INCLUDE sim/include
  DEPS flyco::hal_livox flyco::hal_dji_rsdk)
