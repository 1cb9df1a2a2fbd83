# Runs the STM32F405 images under QEMU (cmake -P). Variables:
#   MODE     host_vs_target | node_no_chips | no_heap | figures | filters_host_vs_target
#   TOOL     armtwin_fw_tool (host)      QEMU  qemu-system-arm
#   REPLAY_ELF, NODE_ELF                 SIZE, NM  arm-none-eabi-size / -nm
#   WORK_DIR scratch directory           SECONDS  length of the recorded run (default 3)
#   filters_host_vs_target: FILTERS_TOOL armtwin_filters_tool (host), FILTERS_ELF the image,
#   TRIAL_DIR recorded trials (every *.csv), SAMPLES the first rows of each to run (0: all);
#   with SIZE also the image's flash and RAM
if(NOT SECONDS)
  set(SECONDS 3)
endif()
set(QEMU_ARGS -M netduinoplus2 -nographic -monitor none -serial null
              -semihosting-config enable=on,target=native -icount shift=0,sleep=off)

function(run_qemu elf out_rc out_text)
  execute_process(COMMAND ${QEMU} ${QEMU_ARGS} -kernel ${elf}
                  WORKING_DIRECTORY ${WORK_DIR} TIMEOUT 120
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${out_rc} "${rc}" PARENT_SCOPE)
  set(${out_text} "${out}${err}" PARENT_SCOPE)
endfunction()

function(check_no_heap)
  foreach(elf ${ARGN})
    execute_process(COMMAND ${NM} ${elf} RESULT_VARIABLE rc OUTPUT_VARIABLE syms)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${NM} ${elf} failed (${rc})")
    endif()
    string(REGEX MATCHALL "[ \t](_?_?(malloc|calloc|realloc|free|sbrk)(_r)?|_Znwj|_Znaj)\n" hits "${syms}")
    if(hits)
      message(FATAL_ERROR "${elf}: heap functions linked in: ${hits}")
    endif()
    message(STATUS "no heap: ${elf} links no malloc/calloc/realloc/free/_sbrk/operator new")
  endforeach()
endfunction()

# Records on the host (`tool record ARGN` into WORK_DIR), runs `elf` under QEMU in WORK_DIR, then
# compares the host's host_out.bin with the target's `target_out` byte for byte and prints the
# target's instruction counts (`icount`). `what` names the run in messages; `codes` lists the
# image's exit codes (firmware/ports/stm32f405/startup.hpp).
function(host_vs_qemu tool elf target_out icount what codes)
  file(REMOVE_RECURSE ${WORK_DIR})
  file(MAKE_DIRECTORY ${WORK_DIR})
  execute_process(COMMAND ${tool} record ${ARGN} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: the host run failed (${rc})")
  endif()
  run_qemu(${elf} rc text)
  message(STATUS "qemu: ${text}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: QEMU exited with ${rc} (${codes}, 101-107 fault)")
  endif()
  execute_process(COMMAND ${tool} compare ${WORK_DIR}/host_out.bin ${WORK_DIR}/${target_out}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: host and target outputs differ")
  endif()
  execute_process(COMMAND ${tool} stats ${WORK_DIR}/${icount} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: no instruction counts from the target")
  endif()
endfunction()

function(host_vs_target)
  host_vs_qemu(${TOOL} ${REPLAY_ELF} replay_out.bin replay_icount.bin "replay"
               "0 ok, 10+ReplayError, 20 file open" ${WORK_DIR} ${SECONDS})
endfunction()

# Flash and RAM of one image (arm-none-eabi-size -A), beside the chip's 1 MB and 128 KB.
function(image_figures elf)
  execute_process(COMMAND ${SIZE} -A ${elf} OUTPUT_VARIABLE out)
  execute_process(COMMAND ${SIZE} ${elf} OUTPUT_VARIABLE tot)
  message(STATUS "${elf}\n${tot}${out}")
  # Flash = .isr_vector + .text + .ARM.exidx + .init_array + .data; RAM = .data + .bss + .stack.
  set(flash 0)
  set(ram 0)
  foreach(sec .isr_vector .text .ARM.extab .ARM.exidx .init_array .data .bss .stack)
    string(REGEX MATCH "\n\\${sec}[ \t]+([0-9]+)" m "${out}")
    if(m)
      set(v ${CMAKE_MATCH_1})
      if(sec STREQUAL ".bss" OR sec STREQUAL ".stack")
        math(EXPR ram "${ram} + ${v}")
      elseif(sec STREQUAL ".data")
        math(EXPR ram "${ram} + ${v}")
        math(EXPR flash "${flash} + ${v}")
      else()
        math(EXPR flash "${flash} + ${v}")
      endif()
    endif()
  endforeach()
  math(EXPR flash_kb10 "${flash} * 10 / 1024")
  math(EXPR ram_kb10 "${ram} * 10 / 1024")
  message(STATUS "FIGURE ${elf}: flash ${flash} B (${flash_kb10}/10 KB of 1024 KB), "
                 "RAM ${ram} B incl. stack (${ram_kb10}/10 KB of 128 KB)")
endfunction()

# Madgwick and VQF (filter_replay.hpp): the trial converted and run on the host, the same bytes
# run by armtwin_filters under QEMU; outputs equal bit for bit, instructions per update printed.
function(filters_host_vs_target trial dir)
  set(WORK_DIR ${dir})
  host_vs_qemu(${FILTERS_TOOL} ${FILTERS_ELF} filters_out.bin filters_icount.bin "${trial}"
               "0 ok, 10+FilterReplayError, 20 file open" ${trial} ${dir} ${SAMPLES})
endfunction()

if(MODE STREQUAL "host_vs_target")
  host_vs_target()
elseif(MODE STREQUAL "filters_host_vs_target")
  if(SIZE)
    image_figures(${FILTERS_ELF})
  endif()
  check_no_heap(${FILTERS_ELF})
  file(GLOB trials ${TRIAL_DIR}/*.csv)
  if(NOT trials)
    message(FATAL_ERROR "no *.csv trials in '${TRIAL_DIR}'")
  endif()
  list(SORT trials)
  foreach(trial ${trials})
    get_filename_component(name ${trial} NAME_WE)
    filters_host_vs_target(${trial} ${WORK_DIR}/${name})
  endforeach()
elseif(MODE STREQUAL "node_no_chips")
  # The node never exits: it runs without attitude, reinitialising the missing IMU. Its UART to
  # the other node (USART2, QEMU's second serial port) is captured for a few seconds of wall
  # time, then QEMU is stopped and the frames are decoded.
  file(MAKE_DIRECTORY ${WORK_DIR})
  file(REMOVE ${WORK_DIR}/link.bin)
  execute_process(COMMAND ${QEMU} -M netduinoplus2 -nographic -monitor none -serial null
                          -serial file:${WORK_DIR}/link.bin
                          -semihosting-config enable=on,target=native -icount shift=0,sleep=off
                          -kernel ${NODE_ELF}
                  WORKING_DIRECTORY ${WORK_DIR} TIMEOUT 10
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "qemu: ${rc} ${out}${err}")
  if(rc MATCHES "^[0-9]+$")
    message(FATAL_ERROR "node image without chips exited (${rc}): a node must run on without its IMU")
  endif()
  execute_process(COMMAND ${TOOL} frames ${WORK_DIR}/link.bin
                  RESULT_VARIABLE rc OUTPUT_VARIABLE frames ERROR_VARIABLE err)
  message(STATUS "${frames}${err}")
  # The slave (strap PB0 low under QEMU) sends Euler frames from its first tick when the IMU did
  # not come up, every one flagged: no attitude, the IMU absent.
  if(NOT rc EQUAL 0 OR NOT frames MATCHES " ([1-9][0-9]*) Euler, [0-9]+ sync, 0 host, 0 with an attitude"
     OR NOT frames MATCHES " imu_absent" OR NOT frames MATCHES " no_attitude")
    message(FATAL_ERROR "the node's frames without chips must report imu_absent and no_attitude, none with an attitude")
  endif()
elseif(MODE STREQUAL "no_heap")
  check_no_heap(${REPLAY_ELF} ${NODE_ELF})
elseif(MODE STREQUAL "figures")
  foreach(elf ${NODE_ELF} ${REPLAY_ELF})
    image_figures(${elf})
  endforeach()
  check_no_heap(${REPLAY_ELF} ${NODE_ELF})
  host_vs_target()
else()
  message(FATAL_ERROR "qemu_run.cmake: unknown MODE '${MODE}'")
endif()
