# Fusion tests: every filter in float and double, plus the cross-compile check of the headers.
set(ARMTWIN_FUSION_TESTS portable_math_test quaternion_test mahony_test euler_ekf_test mahony_ekf_test
                         madgwick_test vqf_test robust_gates_test finite_guard_test
                         param_fields_test)
foreach(t ${ARMTWIN_FUSION_TESTS})
  armtwin_add_test(NAME fusion_${t} SOURCES ${t}.cpp LIBS armtwin::fusion LABELS fusion)
  target_compile_options(fusion_${t} PRIVATE ${ARMTWIN_FUSION_HOST_WARNINGS})
endforeach()

# "target": compile every fusion header for the Cortex-M4F with the firmware's exact flags and
# the float Scalar; any warning (e.g. -Wdouble-promotion) or error fails the test.
if(ARMTWIN_BUILD_TARGET)
  find_program(ARMTWIN_ARM_GXX arm-none-eabi-g++)
  if(ARMTWIN_ARM_GXX)
    add_test(NAME fusion_target_compile
             COMMAND ${ARMTWIN_ARM_GXX} -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
                     -std=c++17 -O2 -fno-exceptions -fno-rtti -ffp-contract=off -Wall -Wextra
                     -Wdouble-promotion -DEIGEN_NO_MALLOC -DEIGEN_DONT_VECTORIZE -I/usr/include/eigen3
                     -I${PROJECT_SOURCE_DIR} -c ${CMAKE_CURRENT_SOURCE_DIR}/target_compile.cpp
                     -o ${CMAKE_CURRENT_BINARY_DIR}/fusion_target_compile.o
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  else()
    # Reported as a failure, never as a silent pass.
    add_test(NAME fusion_target_compile
             COMMAND ${CMAKE_COMMAND} -E echo "arm-none-eabi-g++ not found: cannot check target")
    set_tests_properties(fusion_target_compile PROPERTIES WILL_FAIL FALSE
                         FAIL_REGULAR_EXPRESSION "not found")
  endif()
  set_property(TEST fusion_target_compile APPEND PROPERTY FAIL_REGULAR_EXPRESSION "warning:")
  set_property(TEST fusion_target_compile APPEND PROPERTY LABELS target fusion)
endif()
