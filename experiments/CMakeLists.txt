# experiments/: scenario files, the runner, scoring, reports, and the armtwin CLI.
add_library(armtwin_experiments_scenario
  scenario/quantity.cpp
  scenario/toml_reader.cpp)
add_library(armtwin::experiments_scenario ALIAS armtwin_experiments_scenario)
target_link_libraries(armtwin_experiments_scenario PUBLIC armtwin::root tomlplusplus::tomlplusplus Eigen3::Eigen)

add_library(armtwin_experiments_scoring scoring/metrics.cpp)
add_library(armtwin::experiments_scoring ALIAS armtwin_experiments_scoring)
target_link_libraries(armtwin_experiments_scoring PUBLIC armtwin::root Eigen3::Eigen)

add_library(armtwin_experiments scenario/scenario.cpp)
add_library(armtwin::experiments ALIAS armtwin_experiments)
target_link_libraries(armtwin_experiments PUBLIC armtwin::experiments_scenario armtwin::sim_truth armtwin::models)

# The user's entry point, at the top of the build tree: build/armtwin.
add_executable(armtwin cli/armtwin.cpp cli/commands.cpp cli/truth_command.cpp)
target_link_libraries(armtwin PRIVATE armtwin::experiments CLI11::CLI11)
set_target_properties(armtwin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
