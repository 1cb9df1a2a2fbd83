# The experiment suite (docs/suite.md): generated runs over points and seeds, tables, plots
# (python3 + matplotlib at run time), stills (sim/render when built) and the HTML report.
add_library(armtwin_experiments_suite
  suite.cpp suite_definition.cpp scenario_text.cpp suite_runs.cpp
  tables.cpp tables_common.cpp tables_static.cpp tables_rig.cpp tables_elbow.cpp
  tables_goniometer.cpp tables_tracking.cpp tables_algorithms.cpp
  report.cpp still.cpp notes.cpp ekf_sweep.cpp text.cpp)
add_library(armtwin::experiments_suite ALIAS armtwin_experiments_suite)
# The EKF sweep replays the rig runs' sensor streams (experiments/tuning).
target_link_libraries(armtwin_experiments_suite PUBLIC armtwin::experiments_runner
                                                       armtwin::experiments_tuning
                                                       armtwin::experiments_report
                                                       nlohmann_json::nlohmann_json)
find_package(Threads REQUIRED)
target_link_libraries(armtwin_experiments_suite PRIVATE Threads::Threads)
if(TARGET armtwin::sim_render)
  target_link_libraries(armtwin_experiments_suite PRIVATE armtwin::sim_render)
  target_compile_definitions(armtwin_experiments_suite PRIVATE ARMTWIN_SUITE_HAVE_RENDER=1)
endif()
