# Tests of firmware/tools/ (the fusion file reader and the firmware build's header tool).

# The firmware build's fusion header, generated from a tuned file by the build's own generator,
# compiled into a test that compares it with the runner's reading of the same file.
set(_tuned_dir ${CMAKE_CURRENT_BINARY_DIR}/tuned_generated)
set(_tuned_header ${_tuned_dir}/firmware/node/build_fusion_params.hpp)
add_custom_command(OUTPUT ${_tuned_header}
  COMMAND $<TARGET_FILE:armtwin_fusion_header> ${CMAKE_CURRENT_SOURCE_DIR}/tuned_fusion.toml
          ${_tuned_header}
  DEPENDS armtwin_fusion_header ${CMAKE_CURRENT_SOURCE_DIR}/tuned_fusion.toml
  VERBATIM)
armtwin_add_test(NAME firmware_fusion_file_test
  SOURCES fusion_file_test.cpp ${_tuned_header}
  LIBS armtwin::firmware_fusion_file)
target_include_directories(firmware_fusion_file_test BEFORE PRIVATE ${_tuned_dir})
target_compile_definitions(firmware_fusion_file_test PRIVATE
  TUNED_FUSION_TOML="${CMAKE_CURRENT_SOURCE_DIR}/tuned_fusion.toml"
  ARMTWIN_FUSION_HEADER_TOOL="$<TARGET_FILE:armtwin_fusion_header>")
