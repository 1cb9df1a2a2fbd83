# sim/truth: physics ground truth at 1 kHz from MuJoCo, truth from a recorded trajectory, and
# its CSV stream.
add_library(armtwin_sim_truth motion.cpp truth_generator.cpp truth_io.cpp recorded_trajectory.cpp)
add_library(armtwin::sim_truth ALIAS armtwin_sim_truth)
target_link_libraries(armtwin_sim_truth PUBLIC armtwin::models armtwin::root Eigen3::Eigen
                                        PRIVATE armtwin::sim_io)

if(ARMTWIN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
