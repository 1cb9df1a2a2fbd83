# sim/io: file helpers shared by every stage (atomic writes, CSV lines, the config error type),
# the one reader of configuration files with its table of units, and the data directory's lookup.
add_library(armtwin_sim_io text_io.cpp config_error.cpp quantity.cpp toml_reader.cpp data_dir.cpp)
add_library(armtwin::sim_io ALIAS armtwin_sim_io)
target_link_libraries(armtwin_sim_io PUBLIC armtwin::root tomlplusplus::tomlplusplus Eigen3::Eigen)

# data_dir.cpp: an installed program finds <prefix>/share/armtwin from its own <prefix>/bin; the
# build tree's extracted BROAD trials are the fallback beside the source tree.
include(GNUInstallDirs)
file(RELATIVE_PATH _armtwin_bin_to_data ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/armtwin)
set_source_files_properties(data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "ARMTWIN_INSTALL_BIN_TO_DATA=\"${_armtwin_bin_to_data}\";ARMTWIN_BINARY_DIR=\"${CMAKE_BINARY_DIR}\"")
