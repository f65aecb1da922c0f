# SPDX-License-Identifier: Apache-2.0
# mission: the state machine from prompt to delivery with its failsafes (a pure core: the
# mission thread's wrapper feeds it the stages' outputs and carries out what it decides), the
# prompt check, and the "mission" parameter block.
flyco_library(mission
  SOURCES
    src/mission_types.cpp
    src/mission_params.cpp
    src/mission_prompt.cpp
    src/mission_state_machine.cpp
  DEPS flyco::platform flyco::hal Eigen3::Eigen)
