armtwin_add_test(NAME twin_test
  SOURCES ingest_test.cpp live_feed_test.cpp raw_log_test.cpp arm_mirror_test.cpp loopback_test.cpp
          byte_source_test.cpp node_status_test.cpp receive_loop_test.cpp truth_match_test.cpp
  LIBS armtwin::experiments_twin util
  LABELS experiments twin)

# The live web view in headless Chromium, and the fuzz target.
add_subdirectory(web)
add_subdirectory(fuzz)
