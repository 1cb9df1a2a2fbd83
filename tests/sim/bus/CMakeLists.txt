# Tests of sim/bus.
armtwin_add_test(NAME sim_bus_test
  SOURCES virtual_icm20602_test.cpp virtual_ak8975_test.cpp faults_test.cpp
  LIBS armtwin::sim_bus
  LABELS sim)
