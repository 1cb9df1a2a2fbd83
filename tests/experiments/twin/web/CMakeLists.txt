# The live web view: its HTTP API through httplib's client, and the page in headless Chromium.

# armtwin_add_test hands only the first of several LABELS to the tests it discovers (with CMake
# 3.25 the list loses its escaping on the way through gtest_discover_tests' POST_BUILD script), so
# the labels are set again, in full, by a file ctest includes after the discovered tests.
function(web_test_labels target)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  file(WRITE ${file} "foreach(t IN LISTS ${target}_TESTS)\n"
                     "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${ARGN}\")\n"
                     "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${file})
endfunction()

armtwin_add_test(NAME twin_web_test
  SOURCES web_view_test.cpp
  LIBS armtwin::experiments_twin_web armtwin::httplib nlohmann_json::nlohmann_json
  LABELS experiments twin web)
web_test_labels(twin_web_test experiments twin web)

# Needs /usr/bin/chromium (Debian's chromium package, installed by .ci/install); fails, never
# skips, without it. ARMTWIN_CHROMIUM names another binary.
armtwin_add_test(NAME twin_web_browser_test
  SOURCES web_browser_test.cpp
  LIBS armtwin::experiments_twin_web armtwin::sim_render
  LABELS experiments twin web browser)
web_test_labels(twin_web_browser_test experiments twin web browser)
