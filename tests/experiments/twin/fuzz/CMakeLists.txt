# The receiver under fuzzing (issue 7): the fuzz check replaying corpus/ in the normal suite.

set(fuzz_check ${CMAKE_CURRENT_SOURCE_DIR}/ingest_fuzz_check.hpp)
set(fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# The replay, with the project's compiler (and under ASan/UBSan in the sanitized build).
armtwin_add_test(NAME twin_fuzz_regression_test
  SOURCES ingest_fuzz_regression_test.cpp
  LIBS armtwin::experiments_twin
  LABELS experiments twin)
target_compile_definitions(twin_fuzz_regression_test PRIVATE
  ARMTWIN_TWIN_FUZZ_CORPUS="${fuzz_corpus}")

# Regenerates the seeds: twin_fuzz_make_seeds tests/experiments/twin/fuzz/corpus
add_executable(twin_fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(twin_fuzz_make_seeds PRIVATE armtwin::firmware armtwin::root)
