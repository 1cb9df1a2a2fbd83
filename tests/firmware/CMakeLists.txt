# Tests of firmware/ (docs/firmware.md). The host-vs-target test is added by
# firmware/ports/stm32f405/target.cmake when ARMTWIN_BUILD_TARGET is ON.
armtwin_add_test(NAME firmware_link_test
                 SOURCES link/frames_test.cpp link/decoder_test.cpp
                 LIBS armtwin::firmware)
armtwin_add_test(NAME firmware_drivers_test
                 SOURCES drivers/drivers_test.cpp
                 LIBS armtwin::firmware_host)
armtwin_add_test(NAME firmware_node_test
                 SOURCES node/joint_angles_test.cpp
                 LIBS armtwin::firmware)
armtwin_add_test(NAME firmware_node_core_test
                 SOURCES node/node_core_test.cpp
                 LIBS armtwin::firmware_host)
armtwin_add_test(NAME firmware_node_faults_test
                 SOURCES node/node_faults_test.cpp node/calibration_test.cpp node/roles_faults_test.cpp
                 node/clock_margin_test.cpp
                 LIBS armtwin::firmware_host)
armtwin_add_test(NAME firmware_system_test
                 SOURCES ports/host/simulated_system_test.cpp
                 LIBS armtwin::firmware_host)
armtwin_add_test(NAME firmware_clock_test
                 SOURCES ports/host/node_clock_test.cpp node/roles_test.cpp
                         ports/host/node_clocks_system_test.cpp
                 LIBS armtwin::firmware_host)

# Firmware in the loop (ARMTWIN_BUILD_TARGET): the same record replayed by the host build and by
# the STM32F405 image under QEMU must give bit-identical outputs; the node image without chips
# must report the missing IMU; neither image may link a heap.
if(ARMTWIN_BUILD_TARGET)
  set(_qemu_run ${PROJECT_SOURCE_DIR}/firmware/ports/stm32f405/qemu_run.cmake)
  set(_common -DTOOL=$<TARGET_FILE:armtwin_fw_tool> -DQEMU=${ARMTWIN_QEMU}
              -DSIZE=${ARMTWIN_ARM_SIZE} -DNM=${ARMTWIN_ARM_NM}
              -DREPLAY_ELF=${ARMTWIN_STM32_REPLAY_ELF} -DNODE_ELF=${ARMTWIN_STM32_NODE_ELF})
  add_test(NAME FirmwareTarget.GivenARecordedStreamWhenReplayedUnderQemuThenOutputsEqualTheHostBitForBit
           COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=host_vs_target -DSECONDS=3
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/host_vs_target -P ${_qemu_run})
  add_test(NAME FirmwareTarget.GivenNoChipsUnderQemuWhenTheNodeImageBootsThenItRunsOnReportingNoImu
           COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=node_no_chips
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/node_no_chips -P ${_qemu_run})
  add_test(NAME FirmwareTarget.GivenTheLinkedImagesWhenTheirSymbolsAreListedThenNoHeapIsPresent
           COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=no_heap
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/no_heap -P ${_qemu_run})
  set_tests_properties(
    FirmwareTarget.GivenARecordedStreamWhenReplayedUnderQemuThenOutputsEqualTheHostBitForBit
    FirmwareTarget.GivenNoChipsUnderQemuWhenTheNodeImageBootsThenItRunsOnReportingNoImu
    FirmwareTarget.GivenTheLinkedImagesWhenTheirSymbolsAreListedThenNoHeapIsPresent
    PROPERTIES LABELS "target" TIMEOUT 180)
endif()
armtwin_add_test(NAME firmware_arm_system_test
                 SOURCES ports/host/arm_system_test.cpp
                 LIBS armtwin::firmware_host armtwin::sim_truth)

# Madgwick and VQF on the target against the host (ports/CMakeLists.txt).
add_subdirectory(ports)
# The fusion file reader and the firmware build's header tool (tools/CMakeLists.txt).
add_subdirectory(tools)
