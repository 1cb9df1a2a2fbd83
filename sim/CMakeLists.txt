# sim/: io (the configuration reader, units, files), truth (physics ground truth), sensors (chip
# models), bus (register-level devices), render, world (disturbances of what the chips sense).
foreach(part io truth sensors bus render world)
  add_subdirectory(${part})
endforeach()
