# Small helpers shared by every part's CMakeLists.

# armtwin_unit_test_only(<target>): a target only the GoogleTest executables use; with
# ARMTWIN_BUILD_UNIT_TESTS=OFF it is left out of the default build.
function(armtwin_unit_test_only target)
  if(NOT ARMTWIN_BUILD_UNIT_TESTS)
    set_target_properties(${target} PROPERTIES EXCLUDE_FROM_ALL TRUE)
  endif()
endfunction()

# armtwin_add_test(NAME <name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>])
# One GoogleTest executable, its tests discovered by ctest. Tests run from the source root so
# they can name models/ and fixtures with relative paths. With ARMTWIN_BUILD_UNIT_TESTS=OFF the
# target still exists (so a folder may set its properties) but is neither built nor registered.
function(armtwin_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} armtwin::root GTest::gtest GTest::gmock GTest::gtest_main)
  target_precompile_headers(${T_NAME} REUSE_FROM armtwin_test_pch)
  armtwin_unit_test_only(${T_NAME})
  if(NOT ARMTWIN_BUILD_UNIT_TESTS)
    return()
  endif()
  gtest_discover_tests(${T_NAME} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  # Labels are set by a file ctest includes after the discovered tests: gtest_discover_tests'
  # PROPERTIES loses a list's escaping on the way (CMake 3.25), so only the first label would stick.
  if(T_LABELS)
    set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_labels.cmake)
    file(WRITE ${labels_file} "foreach(t IN LISTS ${T_NAME}_TESTS)\n"
                              "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${T_LABELS}\")\n"
                              "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  endif()
endfunction()
