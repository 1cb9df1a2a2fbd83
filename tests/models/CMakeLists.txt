armtwin_add_test(NAME test_models SOURCES test_arm_model.cpp test_scene.cpp
                 LIBS armtwin::models LABELS models)
