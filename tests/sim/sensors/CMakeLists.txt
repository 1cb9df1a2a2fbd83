# Tests of sim/sensors.
armtwin_add_test(NAME sim_sensors_test
  SOURCES random_test.cpp noise_test.cpp icm20602_test.cpp dlpf_test.cpp ak8975_test.cpp
          param_file_test.cpp kalibr_yaml_test.cpp
  LIBS armtwin::sim_sensors
  LABELS sim)

armtwin_add_test(NAME sim_sensors_identify_test
  SOURCES identify_test.cpp
  LIBS armtwin::sim_sensors
  LABELS sim)
add_subdirectory(fuzz)
