include(GoogleTest)
# One precompiled header for every test target (armtwin_add_test reuses it): GoogleTest, Eigen
# and the standard headers take about half of a test file's compile time.
add_library(armtwin_test_pch OBJECT support/test_pch.cpp)
target_link_libraries(armtwin_test_pch PRIVATE armtwin::root GTest::gtest GTest::gmock Eigen3::Eigen)
target_precompile_headers(armtwin_test_pch PRIVATE
  <gtest/gtest.h> <gmock/gmock.h> <Eigen/Dense>
  <algorithm> <cmath> <filesystem> <fstream> <functional> <map> <numbers> <random> <sstream>
  <string> <vector>)
armtwin_unit_test_only(armtwin_test_pch)
# Tests mirror the source tree: tests/<part>/ holds the tests of <part>/.
foreach(part models sim fusion firmware experiments)
  add_subdirectory(${part})
endforeach()
# The installed package (tests/install/): a separate CMake project against an install, not in
# the sanitizer build.
if(NOT ARMTWIN_SANITIZE)
  add_subdirectory(install)
endif()
