# Tuning on recorded sensor streams (docs/tuning.md).

# The fusion file (best.toml) reader, shared by the runner, and the generator of the firmware
# build's fusion-parameter header from it (firmware/CMakeLists.txt runs it).
add_library(armtwin_experiments_fusion_file fusion_file.cpp)
add_library(armtwin::experiments_fusion_file ALIAS armtwin_experiments_fusion_file)
target_link_libraries(armtwin_experiments_fusion_file PUBLIC armtwin::experiments_scenario armtwin::fusion)
add_executable(armtwin_fusion_header fusion_header_main.cpp)
target_link_libraries(armtwin_fusion_header PRIVATE armtwin::experiments_fusion_file armtwin::sim_io)

add_library(armtwin_experiments_tuning ../runner/sensor_stream.cpp tuner.cpp batch_eval.cpp
  log_streams.cpp lanes/lane_replay.cpp)
add_library(armtwin::experiments_tuning ALIAS armtwin_experiments_tuning)
target_link_libraries(armtwin_experiments_tuning PUBLIC armtwin::experiments_runner)
# A definition's `trial = "02"` names a shipped BROAD trial, extracted into <build>/data/broad.
target_compile_definitions(armtwin_experiments_tuning PRIVATE ARMTWIN_BINARY_DIR="${CMAKE_BINARY_DIR}")
find_package(Threads REQUIRED)
target_link_libraries(armtwin_experiments_tuning PUBLIC Threads::Threads)
# The SIMD lanes (lanes/lane_replay.cpp) select AVX2 for their own functions by pragma; D8 values
# passed between them do not cross any public ABI.
set_source_files_properties(lanes/lane_replay.cpp PROPERTIES COMPILE_OPTIONS "-Wno-psabi")

if(ARMTWIN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(tuning_bench bench/tuning_bench.cpp)
  target_link_libraries(tuning_bench PRIVATE armtwin::experiments_tuning benchmark::benchmark)
endif()
