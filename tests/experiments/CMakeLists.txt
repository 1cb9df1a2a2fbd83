foreach(part scenario scoring recordings runner cli tuning gates suite twin realism python)
  add_subdirectory(${part})
endforeach()
