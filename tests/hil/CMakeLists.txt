# SPDX-License-Identifier: Apache-2.0
# Hardware-in-the-loop: real drivers against the simulated devices, over real sockets.
flyco_test(hil_tests
  SOURCES test_livox_udp.cpp test_gimbal_can.cpp
  DEPS flyco::hal_sim flyco::hal_socketcan
  LABELS hil
  TIMEOUT 120)
