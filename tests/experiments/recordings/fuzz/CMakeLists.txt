# The `armtwin log` readers under fuzzing: a libFuzzer target on the log format file and the CSV log
# (cmake/fuzz.cmake), its bounded run as a test, and the same check replaying corpus/ in the normal
# suite (docs/fuzzing.md).
include(fuzz)
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

armtwin_add_test(NAME experiments_imu_log_fuzz_regression_test
  SOURCES imu_log_fuzz_regression_test.cpp
  LIBS armtwin::experiments)
target_compile_definitions(experiments_imu_log_fuzz_regression_test PRIVATE
  ARMTWIN_IMU_LOG_FUZZ_CORPUS="${corpus}")

# toml++ as the project links it (Debian's shared library): its header-only form under the
# sanitizers stops at once on toml++ 3.3.0's own undefined behaviour (docs/fuzzing.md).
set(src ${PROJECT_SOURCE_DIR})
armtwin_add_fuzzer(NAME imu_log_fuzzer TEST experiments_imu_log_fuzz CORPUS ${corpus}
  RUNS 60000 MAX_LEN 2048
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/imu_log_fuzzer.cpp ${src}/experiments/recordings/imu_log.cpp
          ${src}/experiments/recordings/broad_mat.cpp ${src}/sim/io/toml_reader.cpp ${src}/sim/io/data_dir.cpp
          ${src}/sim/io/quantity.cpp ${src}/sim/io/config_error.cpp
          ${src}/sim/io/text_io.cpp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/imu_log_fuzz_check.hpp ${src}/tests/support/fuzz_files.hpp
          ${src}/experiments/recordings/imu_log.hpp ${src}/sim/io/toml_reader.hpp ${src}/sim/io/data_dir.hpp
          ${src}/sim/io/quantity.hpp
  DEFINES -isystem ${EIGEN3_INCLUDE_DIRS} -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1
  LINK -lmatio -ltomlplusplus)
