# Small helpers shared by every part's CMakeLists.

# armtwin_add_test(NAME <name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
# One GoogleTest executable, its tests discovered by ctest. Tests run from the source root so
# they can name models/ and fixtures with relative paths.
function(armtwin_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} armtwin::root GTest::gtest GTest::gmock GTest::gtest_main)
  # A list of labels must reach the test properties as one escaped list.
  string(REPLACE ";" "\\;" T_LABELS "${T_LABELS}")
  gtest_discover_tests(${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()
