# sim/: truth (physics ground truth), sensors (chip models), bus (register-level devices), render.
foreach(part io truth sensors bus render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
