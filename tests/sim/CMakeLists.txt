foreach(part io truth sensors bus render world)
  add_subdirectory(${part})
endforeach()
