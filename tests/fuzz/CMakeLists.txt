# libFuzzer target of the case loader, and a CTest that runs it for a bounded time over the shipped
# cases as seed corpus. No input may crash, hang (10 s per input) or leak (LeakSanitizer).
add_executable(fuzz_case_loader fuzz_case_loader.cpp)
target_link_libraries(fuzz_case_loader PRIVATE freeflight::config)
target_link_options(fuzz_case_loader PRIVATE -fsanitize=fuzzer,address,undefined)

set(FREEFLIGHT_FUZZ_SECONDS 30 CACHE STRING "Seconds the fuzz CTest runs")
set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
file(MAKE_DIRECTORY ${corpus})
add_test(NAME fuzz_case_loader
  COMMAND $<TARGET_FILE:fuzz_case_loader> -max_total_time=${FREEFLIGHT_FUZZ_SECONDS} -timeout=10
          -rss_limit_mb=2048 -dict=${CMAKE_CURRENT_SOURCE_DIR}/case_keys.dict -print_final_stats=1
          -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${corpus} ${PROJECT_SOURCE_DIR}/cases
          ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
set_tests_properties(fuzz_case_loader PROPERTIES LABELS fuzz TIMEOUT 300)

# The snapshot check of --restart over damaged snapshots (mutations of a valid one). HDF5 keeps global
# allocations to the end of the process: leak detection is off for this target.
add_executable(fuzz_snapshot_reader fuzz_snapshot_reader.cpp)
target_link_libraries(fuzz_snapshot_reader PRIVATE freeflight::io)
target_link_options(fuzz_snapshot_reader PRIVATE -fsanitize=fuzzer,address,undefined)
set(snapshot_corpus ${CMAKE_CURRENT_BINARY_DIR}/snapshot_corpus)
file(MAKE_DIRECTORY ${snapshot_corpus})
add_test(NAME fuzz_snapshot_reader
  COMMAND $<TARGET_FILE:fuzz_snapshot_reader> -max_total_time=${FREEFLIGHT_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
          -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/snapshot- ${snapshot_corpus}
          ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_seeds)
set_tests_properties(fuzz_snapshot_reader PROPERTIES LABELS fuzz TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
