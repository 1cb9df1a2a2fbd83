# Tuning on recorded sensor streams (docs/tuning.md).
add_library(armtwin_experiments_tuning ../runner/sensor_stream.cpp tuner.cpp)
add_library(armtwin::experiments_tuning ALIAS armtwin_experiments_tuning)
target_link_libraries(armtwin_experiments_tuning PUBLIC armtwin::experiments_runner)
find_package(Threads REQUIRED)
target_link_libraries(armtwin_experiments_tuning PUBLIC Threads::Threads)

if(ARMTWIN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(tuning_bench bench/tuning_bench.cpp)
  target_link_libraries(tuning_bench PRIVATE armtwin::experiments_tuning benchmark::benchmark)
endif()

