# SPDX-License-Identifier: Apache-2.0
# Scenarios: modules flown through whole simulated situations (the paper's experiments).
if(TARGET flyco_perception_sim)
  flyco_test(scenario_tests SOURCES test_perception_ablation.cpp
             DEPS flyco::perception_sim flyco::hal_sim flyco::opencv_imgproc LABELS scenario TIMEOUT 600)
endif()
