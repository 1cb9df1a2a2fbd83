# What the fuzz folders share beside armtwin_add_fuzzer (cmake/fuzz.cmake): the test that replays
# committed corpora through the fuzz checks with the project's compiler, and the one TOML reader
# as the TOML-reading fuzzers compile it in.
#
# armtwin_add_corpus_replay(NAME <test> SOURCES <files...> LIBS <libs...> [LABELS <labels...>]
#                           CORPORA <DEFINE>=<dir>...)
# adds the test (armtwin_add_test) with each DEFINE set to its corpus directory as a string.
function(armtwin_add_corpus_replay)
  cmake_parse_arguments(R "" "NAME" "SOURCES;LIBS;LABELS;CORPORA" ${ARGN})
  armtwin_add_test(NAME ${R_NAME} SOURCES ${R_SOURCES} LIBS ${R_LIBS} LABELS ${R_LABELS})
  list(TRANSFORM R_CORPORA REPLACE "^([A-Za-z0-9_]+)=(.*)$" "\\1=\"\\2\"")
  target_compile_definitions(${R_NAME} PRIVATE ${R_CORPORA})
endfunction()

# The TOML reader and what it reads with (units, data directory, errors), and its headers.
set(ARMTWIN_FUZZ_TOML_SOURCES
    ${PROJECT_SOURCE_DIR}/sim/io/toml_reader.cpp ${PROJECT_SOURCE_DIR}/sim/io/data_dir.cpp
    ${PROJECT_SOURCE_DIR}/sim/io/quantity.cpp ${PROJECT_SOURCE_DIR}/sim/io/config_error.cpp)
set(ARMTWIN_FUZZ_TOML_HEADERS
    ${PROJECT_SOURCE_DIR}/sim/io/toml_reader.hpp ${PROJECT_SOURCE_DIR}/sim/io/data_dir.hpp
    ${PROJECT_SOURCE_DIR}/sim/io/quantity.hpp)
# toml++ as the project links it (Debian's shared library): its header-only form under the
# sanitizers stops at once on toml++ 3.3.0's own undefined behaviour (docs/fuzzing.md).
set(ARMTWIN_FUZZ_TOML_DEFINES -isystem ${EIGEN3_INCLUDE_DIRS} -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1)
