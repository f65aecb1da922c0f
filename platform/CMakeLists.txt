# SPDX-License-Identifier: Apache-2.0
# platform: threads, scheduling, clocks, channels, parameters and logging. The only code that
# touches OS scheduling (DESIGN.md section 2).
flyco_library(platform
  SOURCES
    src/monotonic_clock.cpp
    src/sim_clock.cpp
    src/realtime.cpp
    src/thread_group.cpp
    src/worker_pool.cpp
    src/params.cpp
    src/param_file.cpp
    src/log.cpp
    src/child_process.cpp
  DEPS Threads::Threads
  PRIVATE_DEPS flyco_tomlpp)
add_subdirectory(dds)
