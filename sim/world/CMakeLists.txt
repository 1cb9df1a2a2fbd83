# sim/world: the world the chips sense: disturbances (magnets, field gradients, taps, vibration)
# and the worn node (mounting misalignment, soft tissue, strap slip, calibration on a table).
add_library(armtwin_sim_world disturbances.cpp wear.cpp sensed_world.cpp)
add_library(armtwin::sim_world ALIAS armtwin_sim_world)
target_link_libraries(armtwin_sim_world PUBLIC armtwin::root armtwin::sim_sensors Eigen3::Eigen)
