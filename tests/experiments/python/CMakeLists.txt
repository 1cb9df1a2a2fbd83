# The Python module through pytest (its tests are the test_*.py files here): the build's module
# (PYTHONPATH) beside the build's CLI, whose files the tests compare against. An interpreter
# cannot load a sanitized module, so not in the sanitizer build.
if(ARMTWIN_SANITIZE)
  return()
endif()
add_test(NAME Python.GivenTheBuildsModuleWhenPytestRunsItsTestsThenAllPass
         COMMAND ${ARMTWIN_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Python.GivenTheBuildsModuleWhenPytestRunsItsTestsThenAllPass PROPERTIES
                     LABELS "experiments;python;no-sanitize" TIMEOUT 120
                     ENVIRONMENT "PYTHONPATH=${ARMTWIN_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;ARMTWIN_EXE=$<TARGET_FILE:armtwin>")
