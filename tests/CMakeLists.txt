include(GoogleTest)
# Tests mirror the source tree: tests/<part>/ holds the tests of <part>/.
foreach(part models sim fusion firmware experiments)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
