armtwin_add_test(NAME test_models SOURCES test_arm_model.cpp test_scene.cpp
                 LIBS armtwin::models LABELS models)

# The reader under fuzzing (docs/fuzzing.md).
add_subdirectory(fuzz)
