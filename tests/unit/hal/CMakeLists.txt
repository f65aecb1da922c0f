# SPDX-License-Identifier: Apache-2.0
flyco_test(hal_unit_tests
  SOURCES test_checksums.cpp test_livox_protocol.cpp test_packet_tracking.cpp
          test_rsdk_protocol.cpp test_can_transport.cpp
  DEPS flyco::hal_livox flyco::hal_dji_rsdk flyco::hal_socketcan
  LABELS cross hal)
