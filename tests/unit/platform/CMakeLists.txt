# SPDX-License-Identifier: Apache-2.0
# Labelled "cross": these also run on aarch64 under qemu in CI (ctest --preset jetson).
flyco_test(platform_unit_tests
  SOURCES
    test_sim_clock.cpp
    test_monotonic_clock.cpp
    test_rate_loop.cpp
    test_latest_value.cpp
    test_triple_buffer.cpp
    test_spsc_ring.cpp
    test_bounded_mpsc_queue.cpp
    test_realtime.cpp
    test_thread_group.cpp
    test_worker_pool.cpp
    test_params.cpp
    test_param_file.cpp
    test_log.cpp
  DEPS flyco::platform
  LABELS cross platform threads
  TIMEOUT 120)

# Host only: starts host tools (sh, pwd, sleep), which a cross-built test under qemu cannot count on.
flyco_test(platform_process_tests
  SOURCES test_child_process.cpp
  DEPS flyco::platform
  LABELS platform
  TIMEOUT 60)
