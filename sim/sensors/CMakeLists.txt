# sim/sensors: chip-level models of the ICM-20602 and AK8975 and their parameter files.
add_library(armtwin_sim_sensors
  ak8975.cpp
  allan.cpp
  dlpf.cpp
  icm20602.cpp
  identify.cpp
  kalibr_yaml.cpp
  param_file.cpp)
add_library(armtwin::sim_sensors ALIAS armtwin_sim_sensors)
target_link_libraries(armtwin_sim_sensors PUBLIC armtwin::root armtwin::sim_io Eigen3::Eigen tomlplusplus::tomlplusplus)
# Only kalibr_yaml.cpp includes yaml-cpp; as a static library its users still link it.
target_link_libraries(armtwin_sim_sensors PRIVATE yaml-cpp)
