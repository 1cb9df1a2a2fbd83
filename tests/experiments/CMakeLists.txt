foreach(part scenario scoring recordings runner cli tuning gates suite twin realism)
  add_subdirectory(${part})
endforeach()
