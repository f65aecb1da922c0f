# SPDX-License-Identifier: Apache-2.0
# platform/dds: the ground link over Cyclone DDS (unicast-only discovery for 4G, QoS per
# topic kind) carrying opaque packets whose format the payload's own codec defines. Host only
# until the Jetson sysroot carries Cyclone.
if(TARGET CycloneDDS::ddsc)
  enable_language(C)  # idlc generates C type support
  idlc_generate(TARGET flyco_link_idl FILES idl/flyco_link.idl DEFAULT_EXTENSIBILITY final)
  # The generated type support (flyco_link.c) is compiled into this library itself: through
  # idlc's interface target it would reach only direct consumers, not this static library's.
  flyco_library(platform_dds SOURCES src/dds_link.cpp ${CMAKE_CURRENT_BINARY_DIR}/flyco_link.c
                DEPS flyco::platform PRIVATE_DEPS CycloneDDS::ddsc)
  target_include_directories(flyco_platform_dds PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  add_dependencies(flyco_platform_dds flyco_link_idl_generate)
elseif(NOT CMAKE_CROSSCOMPILING)
  message(WARNING "Cyclone DDS not found: platform/dds (the ground link) is not built")
endif()
