include(GoogleTest)
# Tests mirror the source tree: tests/<part>/ holds the tests of <part>/.
foreach(part models sim fusion firmware experiments)
  add_subdirectory(${part})
endforeach()
# The installed package (tests/install/): a separate CMake project against an install, not in
# the sanitizer build.
if(NOT ARMTWIN_SANITIZE)
  add_subdirectory(install)
endif()
