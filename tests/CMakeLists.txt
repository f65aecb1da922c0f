# SPDX-License-Identifier: Apache-2.0
# unit/: algorithm and platform cores; hil/: the onboard stack's drivers and runtime against
# the simulator and HAL mocks; scenario/: modules through whole simulated situations; app/: tests that run the built binaries;
# bench/: Google Benchmark binaries (not run by ctest: run them by hand, see README).
if(FLYCO_BUILD_TESTS)
  add_subdirectory(unit)
  if(FLYCO_BUILD_SIM)
    add_subdirectory(hil)
    add_subdirectory(scenario)
  endif()
  if(FLYCO_BUILD_APPS AND NOT CMAKE_CROSSCOMPILING)
    add_subdirectory(app)
  endif()
endif()
if(FLYCO_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(bench)
  if(FLYCO_BUILD_SIM)
    add_subdirectory(tools)
  endif()
endif()
if(FLYCO_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
