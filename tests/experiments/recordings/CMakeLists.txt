# The MAT-file tests write their fixtures with matio itself.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
armtwin_add_test(NAME experiments_recordings_test
  SOURCES imu_log_test.cpp log_run_test.cpp broad_mat_test.cpp filters_broad_test.cpp
  LIBS armtwin::experiments PkgConfig::MATIO)
target_compile_definitions(experiments_recordings_test PRIVATE ARMTWIN_BINARY_DIR="${CMAKE_BINARY_DIR}")
# The accuracy gates on the shipped BROAD trials (label gates).
armtwin_add_test(NAME experiments_broad_gates_test
  SOURCES broad_gates_test.cpp
  LIBS armtwin::experiments
  LABELS gates)
target_compile_definitions(experiments_broad_gates_test PRIVATE ARMTWIN_BINARY_DIR="${CMAKE_BINARY_DIR}")

# The reader under fuzzing (docs/fuzzing.md).
add_subdirectory(fuzz)
