include(GoogleTest)
# Tests mirror the source tree: tests/<part>/ holds the tests of <part>/.
foreach(part models sim fusion firmware experiments)
  add_subdirectory(${part})
endforeach()
