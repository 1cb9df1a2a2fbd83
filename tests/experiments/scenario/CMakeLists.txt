armtwin_add_test(NAME experiments_scenario_test
  SOURCES scenario_test.cpp
  LIBS armtwin::experiments)
armtwin_add_test(NAME experiments_scenario_disturbances_test
  SOURCES disturbances_scenario_test.cpp
  LIBS armtwin::experiments)
armtwin_add_test(NAME experiments_scenario_fast_motion_test
  SOURCES fast_motion_test.cpp
  LIBS armtwin::experiments)
armtwin_add_test(NAME experiments_scenario_wear_test
  SOURCES wear_scenario_test.cpp
  LIBS armtwin::experiments)

# The reader under fuzzing (docs/fuzzing.md).
add_subdirectory(fuzz)
