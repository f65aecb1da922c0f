# SPDX-License-Identifier: Apache-2.0
flyco_test(hal_unit_tests
  SOURCES test_checksums.cpp test_livox_protocol.cpp test_packet_tracking.cpp
  DEPS flyco::hal_livox
  LABELS cross hal)
