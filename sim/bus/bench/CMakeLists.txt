find_package(benchmark REQUIRED)
add_executable(sensors_bench sensors_bench.cpp)
target_link_libraries(sensors_bench PRIVATE armtwin::sim_bus armtwin::sim_sensors benchmark::benchmark)
