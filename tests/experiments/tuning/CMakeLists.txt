armtwin_add_test(NAME tuning_test
  SOURCES tuner_test.cpp sensor_stream_test.cpp tune_job_test.cpp batch_eval_test.cpp
  LIBS armtwin::experiments_tuning
  LABELS experiments)
armtwin_add_test(NAME tuning_lane_math_test
  SOURCES lanes/lane_math_test.cpp
  LIBS armtwin::fusion
  LABELS experiments)
target_compile_options(tuning_lane_math_test PRIVATE -Wno-psabi)

# The firmware build's fusion header, generated from a tuned file by the build's own generator,
# compiled into a test that compares it with the runner's reading of the same file.
set(_tuned_dir ${CMAKE_CURRENT_BINARY_DIR}/tuned_generated)
set(_tuned_header ${_tuned_dir}/firmware/node/build_fusion_params.hpp)
add_custom_command(OUTPUT ${_tuned_header}
  COMMAND $<TARGET_FILE:armtwin_fusion_header> ${CMAKE_CURRENT_SOURCE_DIR}/tuned_fusion.toml
          ${_tuned_header}
  DEPENDS armtwin_fusion_header ${CMAKE_CURRENT_SOURCE_DIR}/tuned_fusion.toml
  VERBATIM)
armtwin_add_test(NAME tuning_fusion_file_test
  SOURCES fusion_file_test.cpp ${_tuned_header}
  LIBS armtwin::experiments_fusion_file
  LABELS experiments)
target_include_directories(tuning_fusion_file_test BEFORE PRIVATE ${_tuned_dir})
target_compile_definitions(tuning_fusion_file_test PRIVATE
  TUNED_FUSION_TOML="${CMAKE_CURRENT_SOURCE_DIR}/tuned_fusion.toml"
  ARMTWIN_FUSION_HEADER_TOOL="$<TARGET_FILE:armtwin_fusion_header>")
# Tuning on recorded logs: needs the shipped BROAD trials the build extracts (experiments/).
armtwin_add_test(NAME tuning_log_test
  SOURCES log_streams_test.cpp
  LIBS armtwin::experiments_tuning
  LABELS experiments)
