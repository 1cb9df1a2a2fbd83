# sim/io: file helpers shared by every stage (atomic writes, CSV lines, the config error type) and
# the one reader of configuration files with its table of units.
add_library(armtwin_sim_io text_io.cpp config_error.cpp quantity.cpp toml_reader.cpp)
add_library(armtwin::sim_io ALIAS armtwin_sim_io)
target_link_libraries(armtwin_sim_io PUBLIC armtwin::root tomlplusplus::tomlplusplus Eigen3::Eigen)
