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

if(NOT FLYCO_BUILD_SIM)
  return()
endif()
# The simulator: Embree and Assimp stay inside sim/src/world.cpp.
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
flyco_hal_backend(sim
  SOURCES sim/src/livox_emulator.cpp sim/src/rsdk_gimbal_sim.cpp sim/src/world.cpp
          sim/src/lidar_sim.cpp sim/src/camera_sim.cpp sim/src/vehicle_sim.cpp
          sim/src/sim_flight_controller.cpp sim/src/simulator.cpp sim/src/coverage_evaluator.cpp
  INCLUDE sim/include
  DEPS flyco::hal_livox flyco::hal_dji_rsdk flyco::hal_socketcan
  PRIVATE_DEPS embree assimp::assimp)
