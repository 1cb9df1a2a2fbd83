# The `armtwin log` readers under fuzzing: a libFuzzer target on the log format file and the CSV log
# (cmake/fuzz.cmake), its bounded run as a test, and the same check replaying corpus/ in the normal
# suite (docs/fuzzing.md).
include(fuzz)
include(${PROJECT_SOURCE_DIR}/tests/support/fuzz_replay.cmake)
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

armtwin_add_corpus_replay(NAME experiments_imu_log_fuzz_regression_test
  SOURCES imu_log_fuzz_regression_test.cpp
  LIBS armtwin::experiments
  CORPORA ARMTWIN_IMU_LOG_FUZZ_CORPUS=${corpus})

set(src ${PROJECT_SOURCE_DIR})
armtwin_add_fuzzer(NAME imu_log_fuzzer TEST experiments_imu_log_fuzz CORPUS ${corpus}
  RUNS 60000 MAX_LEN 2048
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/imu_log_fuzzer.cpp ${src}/experiments/recordings/imu_log.cpp
          ${src}/experiments/recordings/broad_mat.cpp ${ARMTWIN_FUZZ_TOML_SOURCES}
          ${src}/sim/io/text_io.cpp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/imu_log_fuzz_check.hpp
          ${src}/experiments/recordings/imu_log.hpp ${ARMTWIN_FUZZ_TOML_HEADERS}
  DEFINES ${ARMTWIN_FUZZ_TOML_DEFINES}
  LINK -lmatio -ltomlplusplus)
