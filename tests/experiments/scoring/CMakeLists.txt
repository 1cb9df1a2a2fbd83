armtwin_add_test(NAME experiments_scoring_test
  SOURCES metrics_test.cpp rig_moves_test.cpp tick_score_test.cpp
  LIBS armtwin::experiments_scoring)
