# experiments/: scenario files, the runner, scoring, reports, and the armtwin CLI.
add_library(armtwin_experiments_scoring scoring/metrics.cpp scoring/rig_moves.cpp)
add_library(armtwin::experiments_scoring ALIAS armtwin_experiments_scoring)
target_link_libraries(armtwin_experiments_scoring PUBLIC armtwin::root armtwin::fusion Eigen3::Eigen)

# BROAD's MATLAB trials (v5 and v7.3/HDF5) are read with Debian's libmatio.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
add_library(armtwin_experiments scenario/scenario.cpp scenario/truth_tables.cpp scenario/world_tables.cpp
                                recordings/imu_log.cpp recordings/log_run.cpp recordings/log_table.cpp
                                recordings/broad_mat.cpp)
add_library(armtwin::experiments ALIAS armtwin_experiments)
target_link_libraries(armtwin_experiments PUBLIC armtwin::sim_io armtwin::experiments_scoring
                                                 armtwin::sim_truth armtwin::sim_world armtwin::models armtwin::fusion)
target_link_libraries(armtwin_experiments PUBLIC nlohmann_json::nlohmann_json PRIVATE PkgConfig::MATIO)

# The runner: truth -> virtual chips -> firmware (host build) -> scores.
add_library(armtwin_experiments_runner runner/run_config.cpp runner/faults_config.cpp runner/faults_summary.cpp runner/parallel.cpp
                                        runner/runner.cpp runner/truth_run.cpp runner/progress.cpp)
add_library(armtwin::experiments_runner ALIAS armtwin_experiments_runner)
target_link_libraries(armtwin_experiments_runner PUBLIC armtwin::experiments armtwin::firmware_fusion_file armtwin::firmware_host armtwin::sim_io
                                                        armtwin::sim_sensors nlohmann_json::nlohmann_json)
# runner/parallel.cpp: the one thread pool of experiments/.
find_package(Threads REQUIRED)
target_link_libraries(armtwin_experiments_runner PUBLIC Threads::Threads)

# The commands (experiments/cli/): one file each, parsing options and calling the libraries; a
# library so the tests of a command link it instead of compiling it again.
add_library(armtwin_experiments_cli STATIC cli/commands.cpp cli/truth_command.cpp cli/log_command.cpp
            cli/run_command.cpp cli/render_command.cpp cli/suite_command.cpp cli/tune_command.cpp
            cli/gates_command.cpp cli/twin_command.cpp cli/realism_command.cpp)
add_library(armtwin::experiments_cli ALIAS armtwin_experiments_cli)
target_link_libraries(armtwin_experiments_cli PUBLIC armtwin::experiments armtwin::experiments_runner armtwin::experiments_suite armtwin::experiments_gates armtwin::experiments_twin armtwin::experiments_twin_web armtwin::experiments_realism armtwin::sim_render CLI11::CLI11 nlohmann_json::nlohmann_json)
# The user's entry point, at the top of the build tree: build/armtwin.
add_executable(armtwin cli/armtwin.cpp)
target_link_libraries(armtwin PRIVATE armtwin::experiments_cli)
target_compile_definitions(armtwin PRIVATE ARMTWIN_VERSION="${PROJECT_VERSION}")
# `armtwin --version`'s git revision, taken at every build (cmake/git_revision.cmake).
add_custom_target(armtwin_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${CMAKE_BINARY_DIR}/generated/armtwin/revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/armtwin/revision.hpp VERBATIM)
add_dependencies(armtwin armtwin_git_revision)
target_include_directories(armtwin PRIVATE ${CMAKE_BINARY_DIR}/generated)

# The BROAD trials ship compressed (experiments/data/README.md); unpack them into the build tree.
set(ARMTWIN_BROAD_ARCHIVE ${CMAKE_CURRENT_SOURCE_DIR}/data/broad.tar.xz)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ARMTWIN_BROAD_ARCHIVE})
if(NOT EXISTS ${CMAKE_BINARY_DIR}/data/broad/33_disturbed_attached_magnet_2cm.csv)
  file(ARCHIVE_EXTRACT INPUT ${ARMTWIN_BROAD_ARCHIVE} DESTINATION ${CMAKE_BINARY_DIR}/data/broad)
endif()
set_target_properties(armtwin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Peak memory of `armtwin run` against the run's length (child processes; not a test).
if(ARMTWIN_BUILD_BENCHMARKS)
  add_executable(run_memory_bench runner/bench/run_memory_bench.cpp)
  target_link_libraries(run_memory_bench PRIVATE armtwin::root)
  target_compile_definitions(run_memory_bench PRIVATE ARMTWIN_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(run_memory_bench armtwin)
endif()
add_subdirectory(report)
add_subdirectory(tuning)
add_subdirectory(gates)
add_subdirectory(suite)
add_subdirectory(twin)
add_subdirectory(realism)
# The Python module `armtwin` (docs/python.md); not in the sanitizer build.
add_subdirectory(python)
