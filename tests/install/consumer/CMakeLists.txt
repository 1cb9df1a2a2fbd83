# A user's project on the installed armtwin, as the README's "Install" section writes it:
# find_package, the firmware's filters from armtwin::fusion, a shipped scenario run through the
# exported evaluation library, and an accuracy gate run by the installed program.
# tests/install/install_test.cmake configures, builds and tests it against a temporary prefix.
cmake_minimum_required(VERSION 3.25)
project(armtwin_consumer LANGUAGES CXX)

find_package(armtwin 0.1 CONFIG REQUIRED)
enable_testing()

# The Mahony-EKF alone: header-only, Eigen the only other dependency.
add_executable(fusion_turn fusion_turn.cpp)
target_link_libraries(fusion_turn PRIVATE armtwin::fusion)
add_test(NAME Consumer.FusionFollowsATurnAtARoll COMMAND fusion_turn)

# The whole evaluation library (every static library and what each links).
add_executable(scenario_run scenario_run.cpp)
target_link_libraries(scenario_run PRIVATE armtwin::experiments_runner)
add_test(NAME Consumer.ShippedScenarioRunsThroughTheLibrary
         COMMAND scenario_run ${armtwin_DATA_DIR}/experiments/gates/scenarios/gate_static.toml
                 ${armtwin_DATA_DIR}/models/arm.urdf)
# A program of the user's own is not in <prefix>/bin: it is told where the data is.
set_tests_properties(Consumer.ShippedScenarioRunsThroughTheLibrary PROPERTIES
                     ENVIRONMENT ARMTWIN_DATA_DIR=${armtwin_DATA_DIR})

# The accuracy gate, as a CI job runs it: the imported program on a gates file of the project.
add_test(NAME Consumer.AccuracyGate
         COMMAND armtwin::armtwin gates ${CMAKE_CURRENT_SOURCE_DIR}/gates.toml -q)
