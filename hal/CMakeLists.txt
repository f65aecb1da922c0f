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

# Camera through OpenCV's videoio (V4L2, GStreamer, files). Host only until the Jetson sysroot
# provides OpenCV.
if(TARGET flyco::opencv_videoio AND TARGET flyco::opencv_imgproc)
  flyco_hal_backend(opencv_camera SOURCES opencv_camera/src/opencv_camera.cpp INCLUDE opencv_camera/include
                    DEPS flyco::hal PRIVATE_DEPS flyco::opencv_core flyco::opencv_imgproc flyco::opencv_videoio)
endif()

# DJI Payload SDK flight control: a prebuilt vendor library, never committed. Give its path:
#   -DFLYCO_WITH_DJI_PSDK=ON -DFLYCO_DJI_PSDK_DIR=/opt/Payload-SDK/psdk_lib
# (headers in include/, libpayloadsdk.a in lib/<triplet>-gcc/). Tests build the same adapter
# source against a fake of the functions it calls (tests/fakes/dji_psdk).
option(FLYCO_WITH_DJI_PSDK "Build the DJI PSDK flight-controller adapter" OFF)
set(FLYCO_DJI_PSDK_DIR "" CACHE PATH "DJI Payload SDK psdk_lib folder")
set(FLYCO_PSDK_ADAPTER_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/dji_psdk/src/psdk_flight_controller.cpp
    CACHE INTERNAL "")
set(FLYCO_PSDK_ADAPTER_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/dji_psdk/include CACHE INTERNAL "")
if(FLYCO_WITH_DJI_PSDK)
  if(NOT EXISTS "${FLYCO_DJI_PSDK_DIR}/include/dji_flight_controller.h")
    message(FATAL_ERROR "FLYCO_WITH_DJI_PSDK: no include/dji_flight_controller.h under FLYCO_DJI_PSDK_DIR='${FLYCO_DJI_PSDK_DIR}'")
  endif()
  find_library(FLYCO_PSDK_LIBRARY payloadsdk PATHS "${FLYCO_DJI_PSDK_DIR}/lib/${CMAKE_SYSTEM_PROCESSOR}-linux-gnu-gcc"
               NO_DEFAULT_PATH REQUIRED)
  flyco_hal_backend(dji_psdk SOURCES dji_psdk/src/psdk_flight_controller.cpp INCLUDE dji_psdk/include DEPS flyco::hal)
  target_include_directories(flyco_hal_dji_psdk SYSTEM PRIVATE "${FLYCO_DJI_PSDK_DIR}/include")
  target_link_libraries(flyco_hal_dji_psdk PUBLIC ${FLYCO_PSDK_LIBRARY})
endif()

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
          sim/src/scene.cpp
  INCLUDE sim/include
  DEPS flyco::hal_livox flyco::hal_dji_rsdk flyco::hal_socketcan
  PRIVATE_DEPS embree assimp::assimp flyco_tomlpp)
