armtwin_add_test(NAME tuning_test
  SOURCES tuner_test.cpp sensor_stream_test.cpp tune_job_test.cpp batch_eval_test.cpp
          tune_outputs_test.cpp
  LIBS armtwin::experiments_tuning
  LABELS experiments)
armtwin_add_test(NAME tuning_lane_math_test
  SOURCES lanes/lane_math_test.cpp
  LIBS armtwin::fusion
  LABELS experiments)
target_compile_options(tuning_lane_math_test PRIVATE -Wno-psabi)

# Tuning on recorded logs: needs the shipped BROAD trials the build extracts (experiments/).
armtwin_add_test(NAME tuning_log_test
  SOURCES log_streams_test.cpp
  LIBS armtwin::experiments_tuning
  LABELS experiments)
