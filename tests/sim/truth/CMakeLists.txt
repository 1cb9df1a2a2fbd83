armtwin_add_test(NAME test_sim_truth
                 SOURCES test_truth_generator.cpp test_rig.cpp test_truth_io.cpp test_motion.cpp
                 LIBS armtwin::sim_truth LABELS sim truth)
