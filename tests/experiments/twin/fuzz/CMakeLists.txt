# The receiver under fuzzing (issue 7): a libFuzzer target on the twin's Ingest and the link decoder,
# and one on the raw log reader, built with clang++ directly (cmake/fuzz.cmake), each with a bounded
# deterministic fuzz run as a test, and the same checks replaying their corpora in the normal suite
# (docs/fuzzing.md).
include(fuzz)
include(${PROJECT_SOURCE_DIR}/tests/support/fuzz_replay.cmake)
set(fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(raw_log_corpus ${CMAKE_CURRENT_SOURCE_DIR}/raw_log_corpus)

# The replays, with the project's compiler (and under ASan/UBSan in the sanitized build).
armtwin_add_corpus_replay(NAME twin_fuzz_regression_test
  SOURCES ingest_fuzz_regression_test.cpp raw_log_fuzz_regression_test.cpp
  LIBS armtwin::experiments_twin
  LABELS experiments twin
  CORPORA ARMTWIN_TWIN_FUZZ_CORPUS=${fuzz_corpus} ARMTWIN_RAW_LOG_FUZZ_CORPUS=${raw_log_corpus})

# Regenerates the seeds: twin_fuzz_make_seeds tests/experiments/twin/fuzz/corpus
add_executable(twin_fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(twin_fuzz_make_seeds PRIVATE armtwin::firmware armtwin::root)

set(here ${CMAKE_CURRENT_SOURCE_DIR})
set(src ${PROJECT_SOURCE_DIR})
armtwin_add_fuzzer(NAME twin_ingest_fuzzer TEST twin_ingest_fuzz CORPUS ${fuzz_corpus}
  RUNS 100000 MAX_LEN 1536
  SOURCES ${here}/ingest_fuzzer.cpp ${src}/firmware/link/frames.cpp ${src}/firmware/link/decoder.cpp
          ${src}/experiments/twin/ingest.cpp
  DEPENDS ${here}/ingest_fuzz_check.hpp ${src}/firmware/link/frames.hpp
          ${src}/firmware/link/decoder.hpp ${src}/experiments/twin/ingest.hpp)

armtwin_add_fuzzer(NAME twin_raw_log_fuzzer TEST twin_raw_log_fuzz CORPUS ${raw_log_corpus}
  RUNS 100000 MAX_LEN 4096
  SOURCES ${here}/raw_log_fuzzer.cpp ${src}/experiments/twin/raw_log.cpp
  DEPENDS ${here}/raw_log_fuzz_check.hpp ${src}/experiments/twin/raw_log.hpp
          ${src}/tests/support/fuzz_files.hpp)
