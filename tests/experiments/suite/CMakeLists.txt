# suite_driver: `armtwin suite` alone (the same register_suite_command), run by the command-line
# tests of the suite without the whole armtwin binary.
add_executable(suite_driver suite_driver.cpp)
target_link_libraries(suite_driver PRIVATE armtwin::experiments_cli armtwin::root)
armtwin_unit_test_only(suite_driver)

armtwin_add_test(NAME experiments_suite_test
  SOURCES suite_test.cpp
  LIBS armtwin::experiments_suite
  LABELS experiments)
target_compile_definitions(experiments_suite_test PRIVATE
  ARMTWIN_SUITE_DRIVER="$<TARGET_FILE:suite_driver>")
add_dependencies(experiments_suite_test suite_driver)

armtwin_add_test(NAME experiments_suite_algorithms_test
  SOURCES suite_algorithms_test.cpp
  LIBS armtwin::experiments_suite
  LABELS experiments)
target_compile_definitions(experiments_suite_algorithms_test PRIVATE ARMTWIN_BINARY_DIR="${CMAKE_BINARY_DIR}")

armtwin_add_test(NAME experiments_suite_notes_test
  SOURCES notes_test.cpp tables_test.cpp
  LIBS armtwin::experiments_suite
  LABELS experiments)

armtwin_add_test(NAME experiments_suite_ekf_sweep_test
  SOURCES ekf_sweep_test.cpp
  LIBS armtwin::experiments_suite
  LABELS experiments)

armtwin_add_test(NAME experiments_suite_truth_test
  SOURCES suite_truth_test.cpp
  LIBS armtwin::experiments_suite
  LABELS experiments)
target_compile_definitions(experiments_suite_truth_test PRIVATE
  ARMTWIN_SUITE_DRIVER="$<TARGET_FILE:suite_driver>")
add_dependencies(experiments_suite_truth_test suite_driver)
