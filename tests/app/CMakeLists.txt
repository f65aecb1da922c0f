# SPDX-License-Identifier: Apache-2.0
# Tests of flyco-onboard itself: its thread table and parameters, and the binary run for real.
flyco_test(onboard_app_tests
  SOURCES test_thread_table.cpp test_field_config.cpp test_flash_files.cpp test_cli.cpp
          test_health_monitor.cpp test_onboard_binary.cpp
  DEPS flyco::onboard_app flyco::hal_livox flyco::hal_socketcan
  LABELS app threads
  TIMEOUT 120)
target_compile_definitions(onboard_app_tests PRIVATE
  FLYCO_ONBOARD_BINARY="$<TARGET_FILE:flyco-onboard>"
  FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(onboard_app_tests flyco-onboard)
target_include_directories(onboard_app_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# The drone computer's package (flash/CMakeLists.txt), built with this build's flyco-onboard and
# read back: every file where the system looks for it, the field configuration kept on upgrade.
if(FLYCO_BUILD_TESTS)
  add_test(NAME FlashPackage.HoldsTheBinaryAndTheSystemFilesWhereTheDroneComputerLooks
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DPACKAGE_DIR=${CMAKE_CURRENT_BINARY_DIR}/flash_package
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_flash_package.cmake)
  set_tests_properties(FlashPackage.HoldsTheBinaryAndTheSystemFilesWhereTheDroneComputerLooks
                       PROPERTIES LABELS app TIMEOUT 120)
endif()

if(TARGET flyco-sim)
  flyco_test(sim_stack_tests SOURCES test_baselines.cpp test_planner_camera.cpp test_prediction_scorer.cpp test_return_height.cpp
             test_sim_ground_link.cpp test_reachable_with_prediction.cpp test_truth_surface.cpp DEPS flyco::sim_stack LABELS app)
  target_include_directories(sim_stack_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  flyco_test(sim_app_tests SOURCES test_flyco_sim.cpp LABELS app scenario threads TIMEOUT 180)
  target_compile_definitions(sim_app_tests PRIVATE FLYCO_SIM_BINARY="$<TARGET_FILE:flyco-sim>" FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(sim_app_tests flyco-sim)
  # One short mission end to end (three minutes of simulated flight, about two of wall time in
  # an optimised build): only in optimised, unsanitised builds, where it is quick enough (a
  # debug build flies it 4x slower than real time). CI runs it from the host-release preset
  # (`ctest --preset host-release -L flight`).
  if(NOT FLYCO_SANITIZE AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
    flyco_test(sim_mission_tests SOURCES test_flyco_sim_mission.cpp DEPS flyco::platform LABELS flight TIMEOUT 900)
    target_compile_definitions(sim_mission_tests PRIVATE FLYCO_SIM_BINARY="$<TARGET_FILE:flyco-sim>" FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_include_directories(sim_mission_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    add_dependencies(sim_mission_tests flyco-sim)
  endif()
endif()

# Not under the sanitizers: Cyclone's own threads are not instrumented, and the prediction
# at -O1 with ASan or TSan misses any sensible deadline.
if(TARGET flyco-ground AND TARGET flyco_fake_cellular_link AND NOT FLYCO_SANITIZE)
  flyco_test(prediction_link_tests SOURCES test_prediction_link.cpp
             DEPS flyco::prediction_dds flyco::fake_cellular_link LABELS app prediction TIMEOUT 180)
  target_compile_definitions(prediction_link_tests PRIVATE FLYCO_GROUND_BINARY="$<TARGET_FILE:flyco-ground>")
  target_include_directories(prediction_link_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  add_dependencies(prediction_link_tests flyco-ground)
endif()
