# The scenario reader under fuzzing: a libFuzzer target on parse_scenario (cmake/fuzz.cmake), its
# bounded run as a test, and the same check replaying corpus/ in the normal suite
# (docs/fuzzing.md). The fuzzer links MuJoCo for the scene code's symbols but never calls it.
include(fuzz)
include(${PROJECT_SOURCE_DIR}/tests/support/fuzz_replay.cmake)
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

armtwin_add_corpus_replay(NAME experiments_scenario_fuzz_regression_test
  SOURCES scenario_fuzz_regression_test.cpp
  LIBS armtwin::experiments
  CORPORA ARMTWIN_SCENARIO_FUZZ_CORPUS=${corpus})

set(src ${PROJECT_SOURCE_DIR})
armtwin_add_fuzzer(NAME scenario_fuzzer TEST experiments_scenario_fuzz CORPUS ${corpus}
  RUNS 40000 MAX_LEN 4096 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scenario_fuzzer.cpp ${src}/experiments/scenario/scenario.cpp
          ${src}/experiments/scenario/truth_tables.cpp ${src}/experiments/scenario/world_tables.cpp
          ${ARMTWIN_FUZZ_TOML_SOURCES} ${src}/models/arm_model.cpp ${src}/models/scene.cpp
          ${src}/sim/truth/motion.cpp ${src}/sim/world/wear.cpp ${src}/sim/world/disturbances.cpp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario_fuzz_check.hpp
          ${src}/experiments/scenario/scenario.hpp ${src}/experiments/scenario/scenario_tables.hpp
          ${ARMTWIN_FUZZ_TOML_HEADERS} ${src}/models/arm_model.hpp
          ${src}/models/scene.hpp ${src}/sim/truth/motion.hpp ${src}/sim/truth/truth_generator.hpp
          ${src}/sim/world/wear.hpp ${src}/sim/world/disturbances.hpp
  DEFINES ${ARMTWIN_FUZZ_TOML_DEFINES}
  LINK -ltomlplusplus -lurdfdom_model -lconsole_bridge -ltinyxml -lmujoco)
