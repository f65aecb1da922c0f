# SPDX-License-Identifier: Apache-2.0
# Benchmarks (Google Benchmark). Build with the host-release preset and run by hand:
#   ./build/host-release/tests/bench/bench_channels
#   ./build/host-release/tests/bench/bench_rate_jitter     (as root for the SCHED_FIFO rows)
flyco_bench(bench_channels SOURCES bench_channels.cpp DEPS flyco::platform)
flyco_bench(bench_rate_jitter SOURCES bench_rate_jitter.cpp DEPS flyco::platform)
if(FLYCO_BUILD_SIM)
  #   ./build/host-release/tests/bench/bench_sim
  flyco_bench(bench_sim SOURCES bench_sim.cpp DEPS flyco::hal_sim flyco::mapping flyco::perception_sim flyco::planning_local flyco::control)
  target_include_directories(bench_sim PRIVATE ${PROJECT_SOURCE_DIR}/app/flyco-sim)
  target_compile_definitions(bench_sim PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(FLYCO_BUILD_SIM)
  find_package(octomap QUIET)
  find_package(dynamicEDT3D QUIET)
  if(octomap_FOUND AND dynamicEDT3D_FOUND)
    #   ./build/host-release/tests/bench/bench_mapping
    flyco_bench(bench_mapping SOURCES bench_mapping.cpp
                DEPS flyco::mapping flyco::hal_sim ${OCTOMAP_LIBRARIES} ${DYNAMICEDT3D_LIBRARIES} lzf)
    target_include_directories(bench_mapping SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${DYNAMICEDT3D_INCLUDE_DIRS})
    target_compile_definitions(bench_mapping PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
if(FLYCO_BUILD_SIM AND TARGET flyco_perception_sim)
  #   ./build/host-release/tests/bench/bench_perception
  flyco_bench(bench_perception SOURCES bench_perception.cpp DEPS flyco::perception_sim flyco::hal_sim flyco::opencv_imgproc)
  target_include_directories(bench_perception PRIVATE ${PROJECT_SOURCE_DIR}/tests/scenario)
endif()
#   ./build/host-release/tests/bench/bench_atsp   (reads ../shared/data/tsplib)
flyco_bench(bench_atsp SOURCES bench_atsp.cpp DEPS flyco::planning_global)
target_compile_definitions(bench_atsp PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(FLYCO_BUILD_SIM)
  #   ./build/host-release/tests/bench/bench_global_planner   (reads tests/data/closed)
  flyco_bench(bench_global_planner SOURCES bench_global_planner.cpp DEPS flyco::planning_global flyco::hal_sim)
  target_include_directories(bench_global_planner PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(bench_global_planner PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# liblbfgs only for the comparison; the onboard optimiser is modules/planning/local/src/lbfgs.cpp.
find_library(FLYCO_LIBLBFGS lbfgs)
if(FLYCO_LIBLBFGS AND FLYCO_BUILD_SIM)
  #   ./build/host-release/tests/bench/bench_local_planner
  flyco_bench(bench_local_planner SOURCES bench_local_planner.cpp DEPS flyco::planning_local flyco::hal_sim ${FLYCO_LIBLBFGS})
  target_include_directories(bench_local_planner PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(bench_local_planner PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE CACHE INTERNAL "")
find_package(CGAL QUIET)
if(FLYCO_BUILD_SIM AND TARGET flyco_prediction AND CGAL_FOUND AND NOT FLYCO_SANITIZE)
  #   ./build/host-release/tests/bench/bench_prediction [--trials N] [--only NAME]   (reads ../shared/data/structures)
  flyco_bench(bench_prediction SOURCES bench_prediction.cpp convex_hull.cpp
              DEPS flyco::prediction flyco::hal_sim flyco::planning_global flyco::opencv_imgcodecs flyco::opencv_imgproc CGAL::CGAL)
  target_compile_definitions(bench_prediction PRIVATE FLYCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
