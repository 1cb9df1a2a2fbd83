# The CLI as a user meets it: the README's main command, the help texts, a bad scenario.
# The main command runs the whole short suite; under the sanitizers the suite's own end-to-end test
# (tests/experiments/suite) covers the same code, so this one runs in the Release build only.
set(main_out ${CMAKE_CURRENT_BINARY_DIR}/main_out)
add_test(NAME Cli.GivenTheReadmeMainCommandWhenRunThenTheReportIsWritten
         COMMAND sh -c "rm -rf \"$1\" && \"$0\" main --short --out \"$1\" && test -s \"$1/suite/index.html\" && test -s \"$1/suite/summary.json\" && grep -q '<img' \"$1/suite/index.html\""
                 $<TARGET_FILE:armtwin> ${main_out}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenTheReadmeMainCommandWhenRunThenTheReportIsWritten PROPERTIES
                     LABELS "experiments;cli;no-sanitize" TIMEOUT 600)

foreach(cmd truth check scene run render log broad suite main)
  add_test(NAME Cli.GivenHelpFlagWhen${cmd}ThenItsUsageIsPrinted
           COMMAND $<TARGET_FILE:armtwin> ${cmd} --help)
  set_tests_properties(Cli.GivenHelpFlagWhen${cmd}ThenItsUsageIsPrinted PROPERTIES
                       LABELS "experiments;cli" PASS_REGULAR_EXPRESSION "Usage: .*${cmd}")
endforeach()

# A scenario with the elbow past its limit: a non-zero exit and file:line:col plus the key.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_elbow.toml
     "[scenario]\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"hold\"\n[motion.joints]\nelbow_flexion = \"150 deg\"\n")
add_test(NAME Cli.GivenElbowBeyondItsLimitWhenCheckedThenExitNonZeroNamingLineAndKey
         COMMAND sh -c "out=$(\"$0\" check \"$1\" 2>&1); rc=$?; echo \"$out\"; test $rc -ne 0 && echo \"$out\" | grep -q \"bad_elbow.toml:7:[0-9]*: key 'motion.joints.elbow_flexion': 150 deg is outside\""
                 $<TARGET_FILE:armtwin> ${CMAKE_CURRENT_BINARY_DIR}/bad_elbow.toml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenElbowBeyondItsLimitWhenCheckedThenExitNonZeroNamingLineAndKey PROPERTIES
                     LABELS "experiments;cli")
