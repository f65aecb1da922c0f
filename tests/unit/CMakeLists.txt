# SPDX-License-Identifier: Apache-2.0
add_subdirectory(platform)
add_subdirectory(hal)
if(FLYCO_BUILD_SIM)
  add_subdirectory(sim)
endif()
add_subdirectory(mapping)
add_subdirectory(perception)
add_subdirectory(planning)
