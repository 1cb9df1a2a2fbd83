# The live web view: its HTTP API through httplib's client, and the page in headless Chromium.

armtwin_add_test(NAME twin_web_test
  SOURCES web_view_test.cpp
  LIBS armtwin::experiments_twin_web armtwin::httplib nlohmann_json::nlohmann_json
  LABELS experiments twin web)

# Needs /usr/bin/chromium (Debian's chromium package, installed by .ci/install); fails, never
# skips, without it. ARMTWIN_CHROMIUM names another binary.
armtwin_add_test(NAME twin_web_browser_test
  SOURCES web_browser_test.cpp
  LIBS armtwin::experiments_twin_web armtwin::sim_render
  LABELS experiments twin web browser)
