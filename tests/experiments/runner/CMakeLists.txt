armtwin_add_test(NAME experiments_runner_test
  SOURCES runner_test.cpp
  LIBS armtwin::experiments_runner)
armtwin_add_test(NAME experiments_runner_disturbances_test
  SOURCES runner_disturbances_test.cpp
  LIBS armtwin::experiments_runner)
armtwin_add_test(NAME experiments_runner_algorithm_test
  SOURCES run_algorithm_test.cpp
  LIBS armtwin::experiments_runner armtwin::experiments_tuning)
armtwin_add_test(NAME experiments_run_config_test
  SOURCES run_config_test.cpp run_config_positions_test.cpp
  LIBS armtwin::experiments_runner)
armtwin_add_test(NAME experiments_runner_truth_test
  SOURCES runner_truth_test.cpp
  LIBS armtwin::experiments_runner)
# Fault injection ([[faults]]): the reader, and a short run per fault kind plus the shipped mix.
armtwin_add_test(NAME experiments_runner_faults_test
  SOURCES faults_config_test.cpp faults_run_test.cpp
  LIBS armtwin::experiments_runner)

# `armtwin run` on a node without an attitude: exit 1 and the reason, no table of errors.
foreach(_case absent:Absent wrong_id:WrongId)
  string(REPLACE ":" ";" _case ${_case})
  list(GET _case 0 kind)
  list(GET _case 1 _K)
  set(_f ${CMAKE_CURRENT_BINARY_DIR}/fault_imu_${kind}.toml)
  file(WRITE ${_f}
       "[scenario]\nname = \"fault_imu_${kind}\"\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"rest\"\n"
       "duration = \"2 s\"\n[[faults]]\nnode = \"forearm\"\nchip = \"icm20602\"\nkind = \"${kind}\"\n")
  set(_name FaultsCli.GivenAForearmImu${_K}WhenRunThenExit1NamingTheNodeAndTheFault)
  add_test(NAME ${_name}
           COMMAND sh -c "out=$(\"$0\" run \"$1\" -o \"$2\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 1 && echo \"$out\" | grep -q 'run failed: the forearm node never produced an attitude' && echo \"$out\" | grep -q \"imu_$3\" && ! echo \"$out\" | grep -q 'roll err' && grep -q '\"failures\"' \"$2/metrics.json\""
                   $<TARGET_FILE:armtwin> ${_f} ${CMAKE_CURRENT_BINARY_DIR}/fault_imu_${kind}_out ${kind})
  set_tests_properties(${_name} PROPERTIES LABELS "experiments;cli")
endforeach()
# The one thread pool of experiments/ (runner/parallel.hpp).
armtwin_add_test(NAME experiments_parallel_test
  SOURCES parallel_test.cpp
  LIBS armtwin::experiments_runner)
# The progress reporter of every long job (experiments/runner/progress.hpp).
armtwin_add_test(NAME experiments_progress_test
  SOURCES progress_test.cpp
  LIBS armtwin::experiments_runner
  LABELS experiments)
