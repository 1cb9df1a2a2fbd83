# Toolchain file for the STM32F405 (Cortex-M4F, hard float) with Debian's gcc-arm-none-eabi 12 and
# newlib. Used by firmware/ports/stm32f405 (built from the main build as an ExternalProject).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

find_program(CMAKE_C_COMPILER arm-none-eabi-gcc REQUIRED)
find_program(CMAKE_CXX_COMPILER arm-none-eabi-g++ REQUIRED)
find_program(CMAKE_ASM_COMPILER arm-none-eabi-gcc REQUIRED)
find_program(ARMTWIN_ARM_SIZE arm-none-eabi-size)
find_program(ARMTWIN_ARM_NM arm-none-eabi-nm)
find_program(ARMTWIN_ARM_OBJCOPY arm-none-eabi-objcopy)

# Compiler checks cannot link a bare-metal executable without a linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(ARMTWIN_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
# -ffp-contract=off: no VFMA contraction, so float results equal the host's (notes/platform.md).
# -fno-math-errno: sqrtf becomes one vsqrt.f32.
set(CMAKE_C_FLAGS_INIT "${ARMTWIN_CPU_FLAGS} -ffp-contract=off -fno-math-errno -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${ARMTWIN_CPU_FLAGS} -ffp-contract=off -fno-math-errno -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${ARMTWIN_CPU_FLAGS} -nostartfiles --specs=nano.specs -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
