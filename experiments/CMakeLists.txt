# experiments/: scenario files, the runner, scoring, reports, and the armtwin CLI.
add_library(armtwin_experiments_scenario
  scenario/quantity.cpp
  scenario/toml_reader.cpp)
add_library(armtwin::experiments_scenario ALIAS armtwin_experiments_scenario)
target_link_libraries(armtwin_experiments_scenario PUBLIC armtwin::root tomlplusplus::tomlplusplus Eigen3::Eigen)

add_library(armtwin_experiments_scoring scoring/metrics.cpp)
add_library(armtwin::experiments_scoring ALIAS armtwin_experiments_scoring)
target_link_libraries(armtwin_experiments_scoring PUBLIC armtwin::root Eigen3::Eigen)
