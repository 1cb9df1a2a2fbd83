# Tuning on recorded sensor streams (docs/tuning.md).

add_library(armtwin_experiments_tuning sensor_stream.cpp params.cpp objective.cpp
  journal.cpp search.cpp tune_definition.cpp stream_cache.cpp evaluation.cpp tune_outputs.cpp
  tune_job.cpp tune_bench.cpp batch_eval.cpp log_streams.cpp lanes/lane_replay.cpp)
add_library(armtwin::experiments_tuning ALIAS armtwin_experiments_tuning)
target_link_libraries(armtwin_experiments_tuning PUBLIC armtwin::experiments_runner armtwin::experiments_report)
find_package(Threads REQUIRED)
target_link_libraries(armtwin_experiments_tuning PUBLIC Threads::Threads)
# The SIMD lanes (lanes/lane_replay.cpp) select AVX2 for their own functions by pragma; D8 values
# passed between them do not cross any public ABI.
# -O3 whatever the build type: below it GCC 12.2 leaves the fusion templates instantiated for the
# AVX2 vectors out of line and stops with an internal compiler error (convert_move, expr.cc:220).
set_source_files_properties(lanes/lane_replay.cpp PROPERTIES COMPILE_OPTIONS "-Wno-psabi;-O3")

if(ARMTWIN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(tuning_bench bench/tuning_bench.cpp)
  target_link_libraries(tuning_bench PRIVATE armtwin::experiments_tuning benchmark::benchmark)
endif()
