# The installed package from a user's side (tests/install/CMakeLists.txt runs it as one ctest):
#   1. the build installed into a fresh prefix (cmake --install BUILD --prefix WORK/prefix);
#   2. consumer/ configured with CMAKE_PREFIX_PATH = the prefix, built, and its tests run (the
#      filter, the evaluation library, the gate through armtwin::armtwin);
#   3. the installed program run from WORK, outside both trees, on its own shipped data: `check`
#      on every shipped scenario and `broad` on the installed trials; then, with the installed arm
#      model moved away, `check` must fail naming the installed path (it read the prefix's data,
#      not the source tree's, which still has the file).
# cmake -DBUILD_DIR=... -DCONSUMER_DIR=... -DWORK_DIR=... -DGENERATOR=... -P install_test.cmake
foreach(v BUILD_DIR CONSUMER_DIR WORK_DIR GENERATOR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_test.cmake: -D${v}=... is required")
  endif()
endforeach()
set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer)
set(data ${prefix}/share/armtwin)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
unset(ENV{ARMTWIN_DATA_DIR})

# run(<name> <expected exit code> <command...>): stdout and stderr into OUT_<name> and ERR_<name>.
function(run name expected_rc)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${name}: exit ${rc}")
  if(NOT rc STREQUAL "${expected_rc}")
    message(FATAL_ERROR "${name}: exit ${rc}, expected ${expected_rc}\n"
                        "command: ${ARGN}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  set(OUT_${name} "${out}" PARENT_SCOPE)
  set(ERR_${name} "${err}" PARENT_SCOPE)
endfunction()

# 1. Install.
run(install 0 ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/armtwin include/armtwin/fusion/mahony_ekf.hpp
          include/armtwin/firmware/node/build_fusion_params.hpp
          share/armtwin/models/arm.urdf share/armtwin/experiments/suite/suite.toml
          share/armtwin/data/broad/02_undisturbed_slow_rotation_B.csv)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install: ${prefix}/${f} is missing")
  endif()
endforeach()
file(GLOB config ${prefix}/lib*/cmake/armtwin/armtwinConfig.cmake
                 ${prefix}/lib/*/cmake/armtwin/armtwinConfig.cmake)
if(NOT config)
  message(FATAL_ERROR "install: no lib/cmake/armtwin/armtwinConfig.cmake under ${prefix}")
endif()
# No installed target may point a user at the source or build tree.
file(GLOB targets ${prefix}/lib*/cmake/armtwin/armtwinTargets*.cmake
                  ${prefix}/lib/*/cmake/armtwin/armtwinTargets*.cmake)
get_filename_component(source_root ${CONSUMER_DIR}/../../.. ABSOLUTE)
foreach(t IN LISTS targets)
  file(READ ${t} text)
  foreach(tree ${source_root} ${BUILD_DIR})
    string(FIND "${text}" "${tree}/" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "install: ${t} names the tree ${tree}")
    endif()
  endforeach()
endforeach()

# 2. The user's project.
run(consumer_configure 0 ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${consumer_build} -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(consumer_build 0 ${CMAKE_COMMAND} --build ${consumer_build})
run(consumer_test 0 ${CMAKE_CTEST_COMMAND} --test-dir ${consumer_build} --output-on-failure)
message(STATUS "${OUT_consumer_test}")
string(REGEX MATCH "100% tests passed, 0 tests failed out of 3" all_passed "${OUT_consumer_test}")
if(NOT all_passed)
  message(FATAL_ERROR "consumer_test: not all three of the consumer's tests ran and passed")
endif()

# 3. The installed program on the installed data, from outside both trees.
run(check 0 ${prefix}/bin/armtwin check ${data}/experiments/scenarios ${data}/experiments/gates/scenarios)
string(REGEX MATCHALL "\nok " ok_lines "\n${OUT_check}")
list(LENGTH ok_lines n_ok)
file(GLOB shipped ${data}/experiments/scenarios/*.toml ${data}/experiments/gates/scenarios/*.toml)
list(LENGTH shipped n_shipped)
if(NOT n_ok EQUAL n_shipped OR n_ok EQUAL 0)
  message(FATAL_ERROR "check: ${n_ok} scenarios ok of ${n_shipped}:\n${OUT_check}")
endif()
run(broad 0 ${prefix}/bin/armtwin broad)
if(NOT OUT_broad MATCHES "\nmean ")
  message(FATAL_ERROR "broad: no mean row over the installed trials:\n${OUT_broad}")
endif()
file(RENAME ${data}/models/arm.urdf ${data}/models/arm.urdf.away)
run(check_without_model 2 ${prefix}/bin/armtwin check ${data}/experiments/scenarios/static.toml)
file(RENAME ${data}/models/arm.urdf.away ${data}/models/arm.urdf)
string(FIND "${ERR_check_without_model}" "${data}/models/arm.urdf" named)
if(named EQUAL -1)
  message(FATAL_ERROR "check_without_model: the error does not name ${data}/models/arm.urdf:\n"
                      "${ERR_check_without_model}")
endif()
message(STATUS "installed package: consumer built and tested, ${n_ok} shipped scenarios checked "
               "and the trials scored from ${data}")
