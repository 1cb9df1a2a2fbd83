# Runs a fuzz target for a bounded, deterministic run; fails if it finds anything.
#   cmake -DFUZZER=... -DCORPUS=... -DWORK=... -DRUNS=... -DMAX_LEN=... -P run_fuzzer.cmake
# With -DPROBLEM=... (configure found no usable clang++/libFuzzer) it fails with that message.
if(DEFINED PROBLEM)
  message(FATAL_ERROR "${NAME} cannot run: ${PROBLEM}")
endif()
get_filename_component(name "${FUZZER}" NAME)
if(NOT EXISTS "${FUZZER}")
  message(FATAL_ERROR "${FUZZER} is missing: cmake --build <build> --target ${name}")
endif()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/corpus" "${WORK}/artifacts")
# -use_cmp=0: comparison operands include heap addresses, which vary from run to run; without them
# the same seed and run count give the same inputs every time.
execute_process(
  COMMAND "${FUZZER}" -seed=1 -runs=${RUNS} -max_len=${MAX_LEN} -use_cmp=0 -timeout=20
          -print_final_stats=1 "-artifact_prefix=${WORK}/artifacts/" "${WORK}/corpus" "${CORPUS}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB found "${WORK}/artifacts/*")
  message(FATAL_ERROR "the fuzzer failed (exit ${rc}); reproducer: ${found}\n"
          "replay: ${FUZZER} <file>; keep it in ${CORPUS} once fixed")
endif()
