armtwin_add_test(NAME tuning_test
  SOURCES tuner_test.cpp sensor_stream_test.cpp tune_job_test.cpp
  LIBS armtwin::experiments_tuning
  LABELS experiments)
