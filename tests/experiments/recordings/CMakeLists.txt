armtwin_add_test(NAME experiments_recordings_test
  SOURCES imu_log_test.cpp log_run_test.cpp
  LIBS armtwin::experiments)
target_compile_definitions(experiments_recordings_test PRIVATE ARMTWIN_BINARY_DIR="${CMAKE_BINARY_DIR}")
