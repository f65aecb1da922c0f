# SPDX-License-Identifier: Apache-2.0
add_subdirectory(flyco-onboard)
if(FLYCO_BUILD_SIM AND TARGET flyco::opencv_imgcodecs)
  add_subdirectory(flyco-sim)
endif()
if(TARGET flyco_prediction_dds AND TARGET flyco_prediction_onnx)
  add_subdirectory(flyco-ground)
endif()
