# The URDF reader under fuzzing: a libFuzzer target on parse_arm_urdf (cmake/fuzz.cmake), its bounded
# run as a test, and the same check replaying corpus/ in the normal suite (docs/fuzzing.md).
include(fuzz)
include(${PROJECT_SOURCE_DIR}/tests/support/fuzz_replay.cmake)
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

armtwin_add_corpus_replay(NAME models_urdf_fuzz_regression_test
  SOURCES urdf_fuzz_regression_test.cpp
  LIBS armtwin::models
  LABELS models
  CORPORA ARMTWIN_URDF_FUZZ_CORPUS=${corpus})

armtwin_add_fuzzer(NAME urdf_fuzzer TEST models_urdf_fuzz CORPUS ${corpus} RUNS 60000 MAX_LEN 8192
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/urdf_fuzzer.cpp ${PROJECT_SOURCE_DIR}/models/arm_model.cpp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/urdf_fuzz_check.hpp ${PROJECT_SOURCE_DIR}/models/arm_model.hpp
  DEFINES -isystem ${EIGEN3_INCLUDE_DIRS}
  LINK -lurdfdom_model -lconsole_bridge -ltinyxml)
