cmake_minimum_required(VERSION 3.25)
project(armtwin VERSION 0.1.0 LANGUAGES C CXX)

# Host code is C++20; the firmware's shared sources (fusion/, firmware/) stay C++17-clean so the
# same files cross-compile for the Cortex-M4F with arm-none-eabi-g++ 12.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ARMTWIN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ARMTWIN_BUILD_TESTS "Build the test suite" ON)
# OFF: the GoogleTest executables are left out of the default build and out of ctest; the tests
# that run whole programs stay (the CLI, the STM32F405 images under QEMU, the fuzzers, Python, the
# installed package). CI builds them once, in the sanitizer build (.ci/test).
option(ARMTWIN_BUILD_UNIT_TESTS "Build and register the GoogleTest executables" ON)
option(ARMTWIN_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(ARMTWIN_BUILD_TARGET "Cross-build the STM32F405 image and run it under QEMU in the tests" ON)

# No -ffast-math, no -march=native, and no FMA contraction: the fusion results must be bit-identical
# between the host and the Cortex-M4F (see README, "Same numbers on host and target").
add_compile_options(-Wall -Wextra -ffp-contract=off)
if(ARMTWIN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(armtwin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(yaml-cpp REQUIRED)  # Kalibr imu.yaml (sim/sensors/kalibr_yaml)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

set(ARMTWIN_MODELS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models)

# Every part includes headers by their path from the repository root: #include "sim/truth/...";
# installed, from <prefix>/include/armtwin. Only the build knows its source tree (the tests' and
# benchmarks' files); installed code finds its data with sim::io::data_path (sim/io/data_dir.hpp).
include(GNUInstallDirs)
add_library(armtwin_root INTERFACE)
add_library(armtwin::root ALIAS armtwin_root)
target_include_directories(armtwin_root INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/armtwin>)
target_compile_definitions(armtwin_root INTERFACE
                           $<BUILD_INTERFACE:ARMTWIN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}">)

add_subdirectory(models)
add_subdirectory(fusion)
add_subdirectory(sim)
add_subdirectory(firmware)
add_subdirectory(experiments)

# install(), the CMake package and CPack's .deb (cmake/armtwin_install.cmake).
include(armtwin_install)

if(ARMTWIN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
