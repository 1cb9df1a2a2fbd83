# The installed package (cmake/armtwin_install.cmake) as a user's project sees it: the build
# installed into a temporary prefix under this folder's build directory, consumer/ (a separate
# CMake project) built and tested against it, the installed armtwin run on its own data
# (install_test.cmake). Needs the whole build; not in the sanitizer build (tests/CMakeLists.txt).
add_test(NAME Package.InstallThenAUserProjectAndTheInstalledProgramWork
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(Package.InstallThenAUserProjectAndTheInstalledProgramWork PROPERTIES
                     LABELS "no-sanitize;package" TIMEOUT 600)
