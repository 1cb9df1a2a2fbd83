# The Kalibr imu.yaml reader under fuzzing: a libFuzzer target on parse_kalibr_imu_yaml
# (cmake/fuzz.cmake), its bounded run as a test, and the same check replaying corpus/ in the
# normal suite (docs/fuzzing.md). yaml-cpp and toml++ are linked as the project links them
# (Debian's shared libraries), so only armtwin's code is instrumented.
include(fuzz)
include(${PROJECT_SOURCE_DIR}/tests/support/fuzz_replay.cmake)
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

armtwin_add_corpus_replay(NAME sim_sensors_kalibr_fuzz_regression_test
  SOURCES kalibr_fuzz_regression_test.cpp
  LIBS armtwin::sim_sensors
  LABELS sim
  CORPORA ARMTWIN_KALIBR_FUZZ_CORPUS=${corpus})

set(src ${PROJECT_SOURCE_DIR})
armtwin_add_fuzzer(NAME kalibr_fuzzer TEST sim_sensors_kalibr_fuzz CORPUS ${corpus}
  RUNS 60000 MAX_LEN 2048
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/kalibr_fuzzer.cpp ${src}/sim/sensors/kalibr_yaml.cpp
          ${src}/sim/sensors/param_file.cpp ${src}/sim/sensors/icm20602.cpp ${src}/sim/sensors/ak8975.cpp
          ${src}/sim/sensors/dlpf.cpp ${ARMTWIN_FUZZ_TOML_SOURCES} ${src}/sim/io/text_io.cpp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kalibr_fuzz_check.hpp
          ${src}/sim/sensors/kalibr_yaml.hpp ${src}/sim/sensors/param_file.hpp
          ${src}/sim/sensors/icm20602.hpp ${ARMTWIN_FUZZ_TOML_HEADERS}
  DEFINES ${ARMTWIN_FUZZ_TOML_DEFINES}
  LINK -lyaml-cpp -ltomlplusplus)
