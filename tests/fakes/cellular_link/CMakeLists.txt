# SPDX-License-Identifier: Apache-2.0
# A user-space 4G link between two DDS participants on one host (tests and benchmarks).
if(TARGET flyco_platform_dds)
  flyco_library(fake_cellular_link SOURCES src/cellular_link.cpp DEPS flyco::platform flyco::platform_dds flyco::hal)
endif()
