# SPDX-License-Identifier: Apache-2.0
add_subdirectory(flyco-onboard)
# Before flyco-sim, which runs the ground station's request handling in-process.
if(TARGET flyco_prediction)
  add_subdirectory(flyco-ground)
endif()
if(FLYCO_BUILD_SIM AND TARGET flyco::opencv_imgcodecs AND TARGET flyco_ground_responder)
  add_subdirectory(flyco-sim)
endif()
