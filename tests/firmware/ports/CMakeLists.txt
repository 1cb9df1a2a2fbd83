# Firmware in the loop for the filters the node program does not run (Madgwick, VQF): each shipped
# BROAD trial run by the host build and by the STM32F405 image armtwin_filters under QEMU must give
# bit-identical outputs (firmware/ports/stm32f405/filter_replay.hpp); the image links no heap.
# firmware_filter_replay_test checks the replay stream itself on the host.
armtwin_add_test(NAME firmware_filter_replay_test
                 SOURCES filter_replay_test.cpp
                 LIBS armtwin::firmware armtwin::fusion)
target_compile_options(firmware_filter_replay_test PRIVATE ${ARMTWIN_FUSION_HOST_WARNINGS})
if(ARMTWIN_BUILD_TARGET)
  add_executable(armtwin_filters_tool filters_tool.cpp)
  target_link_libraries(armtwin_filters_tool PRIVATE armtwin::firmware armtwin::experiments
                                                     armtwin::sim_io)
  target_compile_options(armtwin_filters_tool PRIVATE ${ARMTWIN_FUSION_HOST_WARNINGS})
  set(_filters_args
      -DMODE=filters_host_vs_target -DFILTERS_TOOL=$<TARGET_FILE:armtwin_filters_tool>
      -DQEMU=${ARMTWIN_QEMU} -DSIZE=${ARMTWIN_ARM_SIZE} -DNM=${ARMTWIN_ARM_NM}
      -DFILTERS_ELF=${ARMTWIN_STM32_FILTERS_ELF} -DTRIAL_DIR=${CMAKE_BINARY_DIR}/data/broad
      -DSAMPLES=0 -P ${PROJECT_SOURCE_DIR}/firmware/ports/stm32f405/qemu_run.cmake)
  add_test(NAME FirmwareTarget.GivenTheBroadTrialsWhenMadgwickAndVqfRunUnderQemuThenOutputsEqualTheHostBitForBit
           COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/filters_host_vs_target
                   ${_filters_args})
  set_tests_properties(
    FirmwareTarget.GivenTheBroadTrialsWhenMadgwickAndVqfRunUnderQemuThenOutputsEqualTheHostBitForBit
    PROPERTIES LABELS "target" TIMEOUT 300)
  # cmake --build <build> --target firmware_filters_figures: the image's flash and RAM, and the
  # instructions per Madgwick and per VQF update on each trial.
  add_custom_target(firmware_filters_figures
    COMMAND ${CMAKE_COMMAND} -DWORK_DIR=${CMAKE_BINARY_DIR}/firmware_filters_figures
            ${_filters_args}
    DEPENDS armtwin_stm32f405 armtwin_filters_tool
    USES_TERMINAL)
endif()

# Faults the host port injects: UART bytes dropped or corrupted, node resets, chip faults through
# the two-node system.
armtwin_add_test(NAME firmware_ports_faults_test
                 SOURCES host/faults_test.cpp
                 LIBS armtwin::firmware_host)
