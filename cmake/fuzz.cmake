# libFuzzer targets, built with clang++ directly (the project builds with g++), each with a bounded,
# deterministic fuzz run as a test (labels fuzz, no-sanitize); docs/fuzzing.md.
#
# armtwin_add_fuzzer(NAME <target> TEST <test> CORPUS <dir> RUNS <n> MAX_LEN <bytes>
#                    SOURCES <files...> [DEPENDS <headers...>] [DEFINES <-D...>] [LINK <flags...>]
#                    [WORKING_DIRECTORY <dir>])
# compiles SOURCES (project sources compiled in, so they are instrumented) with
# -fsanitize=fuzzer,address,undefined into <build dir>/bin/<target>, links the LINK flags (system
# libraries) and adds the test <test>: RUNS inputs of at most MAX_LEN bytes from seed 1, starting
# from the committed CORPUS. Included by each folder with fuzz targets (its variables are scoped to
# that folder); the probe's success is cached, so it runs once.

set(ARMTWIN_FUZZ_FLAGS -std=c++20 -O1 -g -fno-omit-frame-pointer -ffp-contract=off
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Wall -Wextra)

# Probe once by linking a trivial fuzz target (a success is cached).
find_program(ARMTWIN_FUZZ_CXX NAMES clang++ clang++-14 DOC "clang++ with libFuzzer for the fuzz targets")
if(ARMTWIN_FUZZ_CXX AND NOT ARMTWIN_FUZZ_CXX_WORKS)
  set(probe ${CMAKE_BINARY_DIR}/fuzz_probe)
  file(WRITE ${probe}.cpp
    "#include <cstddef>\n#include <cstdint>\n"
    "extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, std::size_t) { return 0; }\n")
  execute_process(COMMAND ${ARMTWIN_FUZZ_CXX} ${ARMTWIN_FUZZ_FLAGS} ${probe}.cpp -o ${probe}
                  RESULT_VARIABLE probe_rc OUTPUT_VARIABLE probe_out ERROR_VARIABLE probe_out)
  if(probe_rc EQUAL 0)
    set(ARMTWIN_FUZZ_CXX_WORKS ON CACHE INTERNAL "clang++ links -fsanitize=fuzzer,address,undefined")
  else()
    set(ARMTWIN_FUZZ_PROBLEM "${ARMTWIN_FUZZ_CXX} cannot link -fsanitize=fuzzer,address,undefined (install libclang-rt-14-dev): ${probe_out}")
  endif()
elseif(NOT ARMTWIN_FUZZ_CXX)
  set(ARMTWIN_FUZZ_PROBLEM "clang++ not found (install the Debian packages clang and libclang-rt-14-dev)")
endif()
if(NOT ARMTWIN_FUZZ_CXX_WORKS AND NOT ARMTWIN_SANITIZE)
  message(WARNING "fuzz targets not built: ${ARMTWIN_FUZZ_PROBLEM}. The tests labelled fuzz will fail.")
endif()

set(ARMTWIN_RUN_FUZZER ${CMAKE_CURRENT_LIST_DIR}/run_fuzzer.cmake)

# The test support headers every target includes (tests/support/fuzz_*.hpp and the like): a
# change to one rebuilds every fuzzer (the custom commands see only the files they list).
file(GLOB _armtwin_fuzz_support CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/../tests/support/*.hpp)

function(armtwin_add_fuzzer)
  cmake_parse_arguments(F "" "NAME;TEST;CORPUS;RUNS;MAX_LEN;WORKING_DIRECTORY"
                        "SOURCES;DEPENDS;DEFINES;LINK" ${ARGN})
  if(NOT F_WORKING_DIRECTORY)
    set(F_WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  if(ARMTWIN_SANITIZE)
    return()  # the fuzzers carry their own sanitizers; the sanitized build skips label no-sanitize
  endif()
  if(ARMTWIN_FUZZ_CXX_WORKS)
    # In bin/: with Ninja, an output at the path of the target of the same name is a clash.
    set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/bin/${F_NAME})
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bin)
    add_custom_command(OUTPUT ${fuzzer}
      COMMAND ${ARMTWIN_FUZZ_CXX} ${ARMTWIN_FUZZ_FLAGS} -I${PROJECT_SOURCE_DIR}
              -DARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" -DARMTWIN_BINARY_DIR="${PROJECT_BINARY_DIR}"
              -DARMTWIN_INSTALL_BIN_TO_DATA="../share/armtwin" ${F_DEFINES} ${F_SOURCES} -o ${fuzzer}
              ${F_LINK}
      DEPENDS ${F_SOURCES} ${F_DEPENDS} ${_armtwin_fuzz_support}
      COMMENT "clang++ -fsanitize=fuzzer,address,undefined: ${F_NAME}"
      VERBATIM)
    add_custom_target(${F_NAME} ALL DEPENDS ${fuzzer})
    # A bounded run, the same every time: fixed seed and run count, a fresh working corpus (new
    # inputs go there, never into the committed corpus), crash reproducers into the build tree.
    add_test(NAME ${F_TEST}
      COMMAND ${CMAKE_COMMAND} -DFUZZER=${fuzzer} -DCORPUS=${F_CORPUS}
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${F_TEST}_run -DRUNS=${F_RUNS} -DMAX_LEN=${F_MAX_LEN}
              -P ${ARMTWIN_RUN_FUZZER}
      WORKING_DIRECTORY ${F_WORKING_DIRECTORY})
  else()
    add_test(NAME ${F_TEST}
      COMMAND ${CMAKE_COMMAND} "-DPROBLEM=${ARMTWIN_FUZZ_PROBLEM}" -DNAME=${F_NAME} -P ${ARMTWIN_RUN_FUZZER})
  endif()
  set_tests_properties(${F_TEST} PROPERTIES LABELS "fuzz;no-sanitize" TIMEOUT 300)
endfunction()
