# sim/bus: SPI / I2C interfaces, register-level virtual ICM-20602 and AK8975 chips, their faults.
add_library(armtwin_sim_bus
  faults.cpp
  i2c.cpp
  virtual_ak8975.cpp
  virtual_icm20602.cpp)
add_library(armtwin::sim_bus ALIAS armtwin_sim_bus)
target_link_libraries(armtwin_sim_bus PUBLIC armtwin::root armtwin::sim_sensors)

# The chip models beside the register-level chips, timed per tick (not a test).
if(ARMTWIN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
