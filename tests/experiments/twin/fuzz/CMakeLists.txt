# The receiver under fuzzing (issue 7): a libFuzzer target on the twin's Ingest and the link decoder,
# built with clang++ directly (the project builds with g++), a bounded deterministic fuzz run as a
# test, and the same check replaying corpus/ in the normal suite (docs/twin.md, "Fuzzing").

set(fuzz_check ${CMAKE_CURRENT_SOURCE_DIR}/ingest_fuzz_check.hpp)
set(fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# The replay, with the project's compiler (and under ASan/UBSan in the sanitized build).
armtwin_add_test(NAME twin_fuzz_regression_test
  SOURCES ingest_fuzz_regression_test.cpp
  LIBS armtwin::experiments_twin
  LABELS experiments twin)
target_compile_definitions(twin_fuzz_regression_test PRIVATE
  ARMTWIN_TWIN_FUZZ_CORPUS="${fuzz_corpus}")

# Regenerates the seeds: twin_fuzz_make_seeds tests/experiments/twin/fuzz/corpus
add_executable(twin_fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(twin_fuzz_make_seeds PRIVATE armtwin::firmware armtwin::root)

# clang++ with the fuzzer runtime: probe once by linking a trivial fuzz target (a success is cached).
find_program(ARMTWIN_FUZZ_CXX NAMES clang++ clang++-14 DOC "clang++ with libFuzzer for the twin's fuzz target")
set(fuzz_flags -std=c++20 -O1 -g -fno-omit-frame-pointer -ffp-contract=off
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Wall -Wextra)
if(ARMTWIN_FUZZ_CXX AND NOT ARMTWIN_FUZZ_CXX_WORKS)
  set(probe ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe)
  file(WRITE ${probe}.cpp
    "#include <cstddef>\n#include <cstdint>\n"
    "extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, std::size_t) { return 0; }\n")
  execute_process(COMMAND ${ARMTWIN_FUZZ_CXX} ${fuzz_flags} ${probe}.cpp -o ${probe}
                  RESULT_VARIABLE probe_rc OUTPUT_VARIABLE probe_out ERROR_VARIABLE probe_out)
  if(probe_rc EQUAL 0)
    set(ARMTWIN_FUZZ_CXX_WORKS ON CACHE INTERNAL "clang++ links -fsanitize=fuzzer,address,undefined")
  else()
    set(fuzz_problem "${ARMTWIN_FUZZ_CXX} cannot link -fsanitize=fuzzer,address,undefined (install libclang-rt-14-dev): ${probe_out}")
  endif()
elseif(NOT ARMTWIN_FUZZ_CXX)
  set(fuzz_problem "clang++ not found (install the Debian packages clang and libclang-rt-14-dev)")
endif()

if(ARMTWIN_FUZZ_CXX_WORKS)
  # In bin/: with Ninja, an output at the path of the target of the same name is a clash.
  set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/bin/twin_ingest_fuzzer)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bin)
  set(fuzz_sources
      ${CMAKE_CURRENT_SOURCE_DIR}/ingest_fuzzer.cpp
      ${PROJECT_SOURCE_DIR}/firmware/link/frames.cpp
      ${PROJECT_SOURCE_DIR}/firmware/link/decoder.cpp
      ${PROJECT_SOURCE_DIR}/experiments/twin/ingest.cpp)
  add_custom_command(OUTPUT ${fuzzer}
    COMMAND ${ARMTWIN_FUZZ_CXX} ${fuzz_flags} -I${PROJECT_SOURCE_DIR} ${fuzz_sources} -o ${fuzzer}
    DEPENDS ${fuzz_sources} ${fuzz_check}
            ${PROJECT_SOURCE_DIR}/firmware/link/frames.hpp
            ${PROJECT_SOURCE_DIR}/firmware/link/decoder.hpp
            ${PROJECT_SOURCE_DIR}/experiments/twin/ingest.hpp
    COMMENT "clang++ -fsanitize=fuzzer,address,undefined: twin_ingest_fuzzer"
    VERBATIM)
  add_custom_target(twin_ingest_fuzzer ALL DEPENDS ${fuzzer})

  # A bounded run, the same every time: fixed seed and run count, a fresh working corpus (new inputs
  # go there, never into the committed corpus/), crash reproducers into the build tree.
  add_test(NAME twin_ingest_fuzz
    COMMAND ${CMAKE_COMMAND} -DFUZZER=${fuzzer} -DCORPUS=${fuzz_corpus}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz_run -DRUNS=100000 -DMAX_LEN=1536
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
else()
  message(WARNING "twin fuzz target not built: ${fuzz_problem}. The test twin_ingest_fuzz will fail.")
  add_test(NAME twin_ingest_fuzz
    COMMAND ${CMAKE_COMMAND} "-DPROBLEM=${fuzz_problem}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
endif()
set_tests_properties(twin_ingest_fuzz PROPERTIES LABELS "fuzz;no-sanitize" TIMEOUT 300)
