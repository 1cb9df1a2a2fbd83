armtwin_add_test(NAME test_sim_io SOURCES atomic_file_test.cpp data_dir_test.cpp quantity_test.cpp
                 toml_reader_test.cpp
                 LIBS armtwin::sim_io LABELS sim io)
