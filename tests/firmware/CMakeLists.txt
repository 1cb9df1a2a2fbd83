# Tests of firmware/ (docs/firmware.md). The host-vs-target test is added by
# firmware/ports/stm32f405/target.cmake when ARMTWIN_BUILD_TARGET is ON.
armtwin_add_test(NAME firmware_link_test
                 SOURCES link/frames_test.cpp link/decoder_test.cpp
                 LIBS armtwin::firmware)
if(TARGET armtwin::firmware_host)
  armtwin_add_test(NAME firmware_drivers_test
                   SOURCES drivers/drivers_test.cpp
                   LIBS armtwin::firmware_host)
endif()
