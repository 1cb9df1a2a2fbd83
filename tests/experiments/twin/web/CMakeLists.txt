# The live web view: its HTTP API and event stream through httplib's client, and the page in
# headless Chromium.

armtwin_add_test(NAME twin_web_test
  SOURCES web_view_test.cpp web_view_connections_test.cpp
  LIBS armtwin::experiments_twin_web armtwin::httplib nlohmann_json::nlohmann_json
  LABELS experiments twin web)

# Needs /usr/bin/chromium (Debian's chromium package, installed by .ci/install); fails, never
# skips, without it. ARMTWIN_CHROMIUM names another binary. The screenshot, the page's state and
# Chromium's log of each test stay under artefacts/ here. Chromium is a program of its own, not
# built with the sanitizers, so the test runs in the sanitizer build too.
armtwin_add_test(NAME twin_web_browser_test
  SOURCES web_browser_test.cpp
  LIBS armtwin::experiments_twin_web armtwin::sim_render nlohmann_json::nlohmann_json
  LABELS experiments twin web browser)
target_compile_definitions(twin_web_browser_test
  PRIVATE ARMTWIN_TEST_ARTEFACTS_DIR="${CMAKE_CURRENT_BINARY_DIR}/artefacts")
