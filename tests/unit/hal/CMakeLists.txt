# SPDX-License-Identifier: Apache-2.0
flyco_test(hal_unit_tests
  SOURCES test_checksums.cpp test_livox_protocol.cpp test_packet_tracking.cpp
          test_rsdk_protocol.cpp test_can_transport.cpp
  DEPS flyco::hal_livox flyco::hal_dji_rsdk flyco::hal_socketcan
  LABELS cross hal)

# The PSDK adapter, compiled from its own source against the fake PSDK.
flyco_test(psdk_adapter_tests
  SOURCES test_psdk_adapter.cpp ${FLYCO_PSDK_ADAPTER_SOURCE}
          ${PROJECT_SOURCE_DIR}/tests/fakes/dji_psdk/src/fake_psdk.cpp
  DEPS flyco::hal
  LABELS cross hal)
if(TARGET psdk_adapter_tests)
  target_include_directories(psdk_adapter_tests PRIVATE ${FLYCO_PSDK_ADAPTER_INCLUDE}
                             ${PROJECT_SOURCE_DIR}/tests/fakes/dji_psdk/include)
endif()

if(TARGET flyco_hal_opencv_camera)
  flyco_test(opencv_camera_tests SOURCES test_opencv_camera.cpp DEPS flyco::hal_opencv_camera flyco::opencv_imgcodecs flyco::opencv_core
             LABELS hal)
endif()
