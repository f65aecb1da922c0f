# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets for the wire-data parsers, run for a bounded time by ctest (fuzz preset).
# FLYCO_FUZZ_SECONDS sets how long each runs; CI uses the default.
set(FLYCO_FUZZ_SECONDS 45 CACHE STRING "Seconds each fuzzer runs under ctest")

# Writes a seed corpus of valid messages made by the project's own encoders.
add_executable(make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE flyco::hal_livox flyco::hal_dji_rsdk)

set(corpus_root ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz_seed_corpus COMMAND make_fuzz_seeds ${corpus_root})
set_tests_properties(fuzz_seed_corpus PROPERTIES FIXTURES_SETUP fuzz_corpus LABELS fuzz)

foreach(target livox rsdk)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE flyco::hal_livox flyco::hal_dji_rsdk)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${target}
           COMMAND fuzz_${target} -max_total_time=${FLYCO_FUZZ_SECONDS} -print_final_stats=1
                   -rss_limit_mb=2048 ${corpus_root}/${target})
  set_tests_properties(fuzz_${target} PROPERTIES FIXTURES_REQUIRED fuzz_corpus LABELS fuzz
                       TIMEOUT 600)
endforeach()

# The prediction link's decoders (host builds with OpenCV and zstd only, like the module).
if(TARGET flyco_prediction)
  add_executable(make_prediction_fuzz_seeds make_prediction_fuzz_seeds.cpp)
  target_link_libraries(make_prediction_fuzz_seeds PRIVATE flyco::prediction flyco::zstd)
  add_test(NAME fuzz_prediction_seed_corpus COMMAND make_prediction_fuzz_seeds ${corpus_root})
  set_tests_properties(fuzz_prediction_seed_corpus PROPERTIES FIXTURES_SETUP fuzz_prediction_corpus LABELS fuzz)
  add_executable(fuzz_prediction fuzz_prediction.cpp)
  target_link_libraries(fuzz_prediction PRIVATE flyco::prediction flyco::zstd)
  target_link_options(fuzz_prediction PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_prediction
           COMMAND fuzz_prediction -max_total_time=${FLYCO_FUZZ_SECONDS} -print_final_stats=1
                   -rss_limit_mb=2048 ${corpus_root}/prediction)
  set_tests_properties(fuzz_prediction PROPERTIES FIXTURES_REQUIRED fuzz_prediction_corpus LABELS fuzz
                       TIMEOUT 600)
endif()
