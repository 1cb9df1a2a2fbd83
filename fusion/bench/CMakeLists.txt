find_package(benchmark REQUIRED)
add_executable(fusion_bench fusion_bench.cpp)
target_link_libraries(fusion_bench PRIVATE armtwin::fusion benchmark::benchmark)
target_compile_options(fusion_bench PRIVATE ${ARMTWIN_FUSION_HOST_WARNINGS})
