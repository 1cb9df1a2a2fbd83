armtwin_add_test(NAME test_sim_render
                 SOURCES test_arm_view.cpp test_render_io.cpp
                 LIBS armtwin::sim_render LABELS sim render)
