# firmware/: the node program for the STM32F405 and its host port (docs/firmware.md).
#   armtwin::firmware       portable core: HAL interfaces, drivers, frames, record/replay, node program
#   armtwin::firmware_host  host port: virtual chips, simulated serial lines, SimulatedSystem
#   armtwin::firmware_fusion_file, armtwin_fusion_header, armtwin_fw_tool  host tools (tools/)
#   ports/stm32f405/        the cross-built target images (an ExternalProject, ARMTWIN_BUILD_TARGET)

set(ARMTWIN_FIRMWARE_CORE_SOURCES
    drivers/icm20602.cpp
    drivers/ak8975.cpp
    link/frames.cpp
    link/decoder.cpp)
set(ARMTWIN_FIRMWARE_REPLAY_SOURCES record/replayer.cpp)
set(ARMTWIN_FIRMWARE_NODE_SOURCES
    node/node_core.cpp
    node/roles.cpp
    node/joint_angles.cpp)

add_library(armtwin_firmware STATIC ${ARMTWIN_FIRMWARE_CORE_SOURCES})
add_library(armtwin::firmware ALIAS armtwin_firmware)
target_link_libraries(armtwin_firmware PUBLIC armtwin::root)
# The same warnings the target build uses; no double may sneak into the float code.
target_compile_options(armtwin_firmware PRIVATE -Wdouble-promotion)

# Host tools of the firmware build. The [fusion] table reader (fusion files, best.toml, a
# scenario's [fusion]; shared with experiments/) and armtwin_fusion_header, which writes the
# firmware's build-time fusion parameters from a fusion file.
add_library(armtwin_firmware_fusion_file STATIC tools/fusion_file.cpp)
add_library(armtwin::firmware_fusion_file ALIAS armtwin_firmware_fusion_file)
target_link_libraries(armtwin_firmware_fusion_file PUBLIC armtwin::root armtwin::fusion armtwin::sim_io)
add_executable(armtwin_fusion_header tools/fusion_header_main.cpp)
target_link_libraries(armtwin_fusion_header PRIVATE armtwin::firmware_fusion_file armtwin::sim_io)

# The fusion parameters the firmware starts from (NodeParams' defaults, on the host and on the
# target): fusion::MahonyEkfParams' defaults, or the [fusion] table of a tuned file.
set(ARMTWIN_FUSION_PARAMS "" CACHE FILEPATH
    "Fusion file (best.toml of armtwin tune) whose values become the firmware's defaults")
set(ARMTWIN_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated CACHE INTERNAL "")
set(_armtwin_fusion_header ${ARMTWIN_GENERATED_DIR}/firmware/node/build_fusion_params.hpp)
add_custom_command(OUTPUT ${_armtwin_fusion_header}
  COMMAND $<TARGET_FILE:armtwin_fusion_header> "${ARMTWIN_FUSION_PARAMS}" ${_armtwin_fusion_header}
  DEPENDS armtwin_fusion_header ${ARMTWIN_FUSION_PARAMS}
  COMMENT "Fusion parameters of the firmware build: ${ARMTWIN_FUSION_PARAMS}"
  VERBATIM)
add_custom_target(armtwin_build_fusion_params DEPENDS ${_armtwin_fusion_header})

target_sources(armtwin_firmware PRIVATE ${ARMTWIN_FIRMWARE_NODE_SOURCES} ${ARMTWIN_FIRMWARE_REPLAY_SOURCES})
target_link_libraries(armtwin_firmware PUBLIC armtwin::fusion)
target_include_directories(armtwin_firmware PUBLIC $<BUILD_INTERFACE:${ARMTWIN_GENERATED_DIR}>)
add_dependencies(armtwin_firmware armtwin_build_fusion_params)

add_library(armtwin_firmware_host STATIC ports/host/simulated_system.cpp ports/host/serial_line.cpp)
add_library(armtwin::firmware_host ALIAS armtwin_firmware_host)
target_link_libraries(armtwin_firmware_host PUBLIC armtwin::firmware armtwin::sim_bus)
add_executable(armtwin_fw_tool tools/fw_tool.cpp)
target_link_libraries(armtwin_fw_tool PRIVATE armtwin::firmware_host armtwin::sim_io)

if(ARMTWIN_BUILD_TARGET)
  include(${CMAKE_CURRENT_SOURCE_DIR}/ports/stm32f405/target.cmake)
else()
  # Switched off in an existing build dir: forget the images so no test refers to them.
  unset(ARMTWIN_STM32_REPLAY_ELF CACHE)
  unset(ARMTWIN_STM32_NODE_ELF CACHE)
  unset(ARMTWIN_STM32_FILTERS_ELF CACHE)
  unset(ARMTWIN_STM32_DIR CACHE)
endif()
