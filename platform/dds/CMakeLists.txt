# SPDX-License-Identifier: Apache-2.0
# platform/dds: the ground link over Cyclone DDS (unicast-only discovery for 4G, QoS per
# topic kind) carrying opaque packets whose format the payload's own codec defines. Host only
# until the Jetson sysroot carries Cyclone.
if(TARGET CycloneDDS::ddsc)
  flyco_library(platform_dds SOURCES src/dds_link.cpp DEPS flyco::platform PRIVATE_DEPS CycloneDDS::ddsc)
  idlc_generate(TARGET flyco_link_idl FILES idl/flyco_link.idl DEFAULT_EXTENSIBILITY final)
  target_link_libraries(flyco_platform_dds PRIVATE flyco_link_idl)
elseif(NOT CMAKE_CROSSCOMPILING)
  message(WARNING "Cyclone DDS not found: platform/dds (the ground link) is not built")
endif()
