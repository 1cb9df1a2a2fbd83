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

foreach(cmd truth check scene run render log broad realism suite main twin device twin-score)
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

# The twin from the command line: the simulated device writes its byte stream into a file, the
# twin replays it as a plain capture into a recording, and the recording is scored and rendered.
# The simulated wearer starts in the model's zero pose facing the model's way, so the heading
# alignment must come out near 0 (within 1 deg).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/twin_elbow.toml
     "[scenario]\nname = \"twin_elbow\"\nseed = 5\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"elbow_ramp\"\nrate = \"40 deg/s\"\nfrom = \"0 deg\"\nto = \"40 deg\"\nhold_before = \"1.5 s\"\nhold_after = \"0.5 s\"\n[fusion]\nlevel_calibration = true\n")
set(twin_out ${CMAKE_CURRENT_BINARY_DIR}/twin_out)
add_test(NAME Cli.GivenADeviceCaptureWhenTheTwinReplaysItThenTheRecordingScoresAndRenders
         COMMAND sh -c "set -e; rm -rf \"$2\"; \"$0\" device \"$1\" --file \"$2/capture.bin\" --speed 0 --drop-every 25 -o \"$2/dev\"; \"$0\" twin --replay \"$2/capture.bin\" --speed 0 --no-http -q -o \"$2/rec\" --scenario \"$1\" --align-heading | tee \"$2/twin.txt\"; grep -q ' lost' \"$2/twin.txt\"; python3 -c 'import json,sys; a=json.load(open(sys.argv[1]))[\"mirror\"][\"heading_alignment_deg\"]; sys.exit(abs(a) > 1.0)' \"$2/rec/stats.json\"; \"$0\" twin-score \"$2/rec\" --truth \"$2/dev/truth.csv\"; test -s \"$2/rec/metrics.json\"; \"$0\" render \"$2/rec\" --still 2.5; test -s \"$2/rec/render/still.png\""
                 $<TARGET_FILE:armtwin> ${CMAKE_CURRENT_BINARY_DIR}/twin_elbow.toml ${twin_out}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenADeviceCaptureWhenTheTwinReplaysItThenTheRecordingScoresAndRenders PROPERTIES
                     LABELS "experiments;cli;twin" TIMEOUT 300)

# The twin given the device's truth: every accepted frame finds its truth sample (the device's
# frames are stamped on the scenario's clock), stats.json and the summary say how many, and a
# truth that is not a truth CSV is refused with exit 2 before a recording is started.
set(twin_truth_out ${CMAKE_CURRENT_BINARY_DIR}/twin_truth_out)
add_test(NAME Cli.GivenTheDevicesTruthWhenTheTwinReplaysWithItThenEveryFrameHasItsTruth
         COMMAND sh -c "set -e; rm -rf \"$2\"; mkdir -p \"$2\"; \"$0\" device \"$1\" --file \"$2/capture.bin\" --speed 0 -q -o \"$2/dev\"; \"$0\" twin --replay \"$2/capture.bin\" --speed 0 --no-http -q -o \"$2/rec\" --truth \"$2/dev/truth.csv\" | tee \"$2/twin.txt\"; python3 -c 'import json,re,sys; s=json.load(open(sys.argv[1])); n=s[\"truth\"][\"frames_with_truth\"]; m=re.search(r\"truth: ([0-9]+) of ([0-9]+) accepted frames\", open(sys.argv[2]).read()); print(n, m.groups()); sys.exit(not (n > 1000 and int(m.group(1)) == n and int(m.group(2)) == n == s[\"frames\"][\"accepted\"]))' \"$2/rec/stats.json\" \"$2/twin.txt\"; if \"$0\" twin --replay \"$2/capture.bin\" --speed 0 --no-http -q -o \"$2/bad\" --truth \"$1\" 2> \"$2/bad.txt\"; then exit 1; else test $? -eq 2; fi; cat \"$2/bad.txt\"; grep -q 'not a truth CSV header' \"$2/bad.txt\"; test ! -e \"$2/bad\""
                 $<TARGET_FILE:armtwin> ${CMAKE_CURRENT_BINARY_DIR}/twin_elbow.toml ${twin_truth_out}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenTheDevicesTruthWhenTheTwinReplaysWithItThenEveryFrameHasItsTruth PROPERTIES
                     LABELS "experiments;cli;twin" TIMEOUT 300)

# A worn scenario (calibrated lying on a table, then donned, with level calibration) through the
# simulated device: its chips see the worn nodes as `armtwin run`'s do, so the twin's scores of
# the device's frames against the device's truth equal the run's within 0.05 deg (over the worn
# window; the frames are 1 in 2 ticks). A device that ignored [wear] scored 45 deg here.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/twin_worn.toml
     "[scenario]\nname = \"twin_worn\"\nseed = 8\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"random\"\nduration = \"8 s\"\nbandwidth = \"0.8 Hz\"\nmax_rate = \"90 deg/s\"\nlead_in = \"2.5 s\"\n[wear]\nmisalignment_std = \"2 deg\"\ncalibration = \"table\"\ntable_time = \"1.2 s\"\ndon_time = \"1 s\"\n[fusion]\nlevel_calibration = true\n[scoring]\nwindow = [\"2.5 s\", \"8 s\"]\n")
set(twin_worn_out ${CMAKE_CURRENT_BINARY_DIR}/twin_worn_out)
add_test(NAME Cli.GivenAWornScenarioWhenTheDeviceIsMirroredThenTheTwinScoresAsTheRun
         COMMAND sh -c "set -e; rm -rf \"$2\"; mkdir -p \"$2\"; \"$0\" device \"$1\" --file \"$2/capture.bin\" --speed 0 -q -o \"$2/dev\"; \"$0\" twin --replay \"$2/capture.bin\" --speed 0 --no-http -q -o \"$2/rec\"; \"$0\" twin-score \"$2/rec\" --truth \"$2/dev/truth.csv\" --window 2.5 8 -q --json \"$2/twin.json\"; \"$0\" run \"$1\" -q -o \"$2/run\"; /usr/bin/python3 -c 'import json,sys; t=json.load(open(sys.argv[1]))[\"nodes\"]; r=json.load(open(sys.argv[2]))[\"nodes\"]; d=[abs(t[n][\"after\"][\"total\"][\"rms_deg\"] - r[n][\"after\"][\"total\"][\"rms_deg\"]) for n in (\"upper_arm\", \"forearm\")]; print(\"twin vs run, after, total rms [deg]:\", [(t[n][\"after\"][\"total\"][\"rms_deg\"], r[n][\"after\"][\"total\"][\"rms_deg\"]) for n in (\"upper_arm\", \"forearm\")]); sys.exit(max(d) > 0.05)' \"$2/twin.json\" \"$2/run/metrics.json\""
                 $<TARGET_FILE:armtwin> ${CMAKE_CURRENT_BINARY_DIR}/twin_worn.toml ${twin_worn_out}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenAWornScenarioWhenTheDeviceIsMirroredThenTheTwinScoresAsTheRun PROPERTIES
                     LABELS "experiments;cli;twin" TIMEOUT 300)

# A capture named by its bare file name in the working directory replays (its folder is the
# empty path, which the check against overwriting its own recording must take as "."), and a
# replay into the folder of its own raw log is refused with exit 2.
set(twin_bare_out ${CMAKE_CURRENT_BINARY_DIR}/twin_bare_out)
add_test(NAME Cli.GivenACaptureInTheWorkingDirectoryWhenReplayedByNameThenItIsRecorded
         COMMAND sh -c "set -e; rm -rf \"$2\"; mkdir -p \"$2\"; cd \"$2\"; \"$0\" device \"$1\" --file capture.bin --speed 0 -q -o dev; \"$0\" twin --replay capture.bin --speed 0 --no-http -q -o rec; test -s rec/frames.csv; if \"$0\" twin --replay rec/raw.atwr --speed 0 --no-http -q -o rec/ 2> refused.txt; then exit 1; else test $? -eq 2; fi; grep -q 'would overwrite its own recording' refused.txt"
                 $<TARGET_FILE:armtwin> ${CMAKE_CURRENT_BINARY_DIR}/twin_elbow.toml ${twin_bare_out})
set_tests_properties(Cli.GivenACaptureInTheWorkingDirectoryWhenReplayedByNameThenItIsRecorded PROPERTIES
                     LABELS "experiments;cli;twin" TIMEOUT 300)

# Bad input: a port out of range, and a replay file that is neither a raw log nor readable.
add_test(NAME Cli.GivenAPortOutOfRangeWhenTheTwinStartsThenItExitsNonZeroNamingIt
         COMMAND sh -c "out=$(\"$0\" twin --udp 99999 --no-http -o \"$1\" 2>&1); rc=$?; echo \"$out\"; test $rc -ne 0 && echo \"$out\" | grep -q 'endpoint \"99999\": port must be 0..65535'"
                 $<TARGET_FILE:armtwin> ${CMAKE_CURRENT_BINARY_DIR}/twin_bad_port)
set_tests_properties(Cli.GivenAPortOutOfRangeWhenTheTwinStartsThenItExitsNonZeroNamingIt PROPERTIES
                     LABELS "experiments;cli;twin")

# The realism table from the command line on the six shipped trials (5 seeds, the README's
# command), then its JSON against the goals the rig meets today (docs/realism.md): the benchmark
# Mahony's ratio synthetic/real within [0.8, 1.25] on the undisturbed trials and [0.67, 1.5] on
# the tapping and stationary-magnet trials, and the firmware defaults failing (above 10 deg) on a
# trial's twin exactly where they fail on the trial. The attached-magnet trial (33) misses both;
# docs/realism.md says which effect its model lacks.
set(realism_out ${CMAKE_CURRENT_BINARY_DIR}/realism_out)
add_test(NAME Cli.GivenShippedTrialsWhenRealismRunsThenTwinsMatchTheRecordings
         COMMAND sh -c "set -e; rm -rf \"$1\"; \"$0\" realism -o \"$1\" --json \"$1/table.json\" -q; test -s \"$1/index.html\"; test -s \"$1/02_undisturbed_slow_rotation_B/errors.png\"; /usr/bin/python3 \"$2\" \"$1/table.json\""
                 $<TARGET_FILE:armtwin> ${realism_out} ${CMAKE_CURRENT_SOURCE_DIR}/check_realism.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenShippedTrialsWhenRealismRunsThenTwinsMatchTheRecordings PROPERTIES
                     LABELS "experiments;cli;realism;gates;no-sanitize" TIMEOUT 600)

# A directory whose trial has no positions: exit 2, the file and the missing columns named.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/realism_bad/no_positions.csv
     "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,ref_qw,ref_qx,ref_qy,ref_qz,movement\n0,0,0,0,0,0,9.81,20,0,-40,1,0,0,0,1\n0.0035,0,0,0,0,0,9.81,20,0,-40,1,0,0,0,1\n")
add_test(NAME Cli.GivenTrialWithoutPositionsWhenRealismRunsThenExit2NamingFileAndColumns
         COMMAND sh -c "out=$(\"$0\" realism \"$1\" --no-plots -o \"$1/out\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q 'no_positions.csv: no reference position (columns ref_px, ref_py, ref_pz)'"
                 $<TARGET_FILE:armtwin> ${CMAKE_CURRENT_BINARY_DIR}/realism_bad
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenTrialWithoutPositionsWhenRealismRunsThenExit2NamingFileAndColumns PROPERTIES
                     LABELS "experiments;cli;realism")

# armtwin log over the shipped trials' folder with our VQF: the per-trial table and the mean,
# JSON with each log's `estimate` and the mean (VQF's published mean over the six is 2.60 deg).
set(log_vqf_json ${CMAKE_CURRENT_BINARY_DIR}/log_vqf.json)
add_test(NAME Cli.GivenTheTrialsFolderWhenLoggedWithVqfThenTableMeanAndJsonEstimate
         COMMAND sh -c "set -e; \"$0\" log \"$1\" --algorithm vqf --json \"$2\" | tee \"$2.txt\"; grep -q '^mean .* 2.60 /' \"$2.txt\"; /usr/bin/python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert len(j[\"logs\"]) == 6; assert abs(j[\"mean\"][\"estimate\"][\"total_rms_deg\"] - 2.60) < 0.05; assert all(\"estimate\" in v and \"after_correction_mahony_ekf\" in v for v in j[\"logs\"].values())' \"$2\""
                 $<TARGET_FILE:armtwin> ${CMAKE_BINARY_DIR}/data/broad ${log_vqf_json}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenTheTrialsFolderWhenLoggedWithVqfThenTableMeanAndJsonEstimate PROPERTIES
                     LABELS "experiments;cli")

# Gains no filter can run with: exit 2 naming the option, before any log is read.
foreach(bad "--kp;nan" "--kp;-5" "--ki;inf")
  list(GET bad 0 opt)
  list(GET bad 1 val)
  add_test(NAME "Cli.GivenLogWithGain${opt}${val}ThenExit2NamingIt"
           COMMAND sh -c "out=$(\"$0\" log \"$1\" $2 $3 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q -- \"$2: a finite gain >= 0 is needed\""
                   $<TARGET_FILE:armtwin> ${CMAKE_BINARY_DIR}/data/broad/02_undisturbed_slow_rotation_B.csv ${opt} ${val}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties("Cli.GivenLogWithGain${opt}${val}ThenExit2NamingIt" PROPERTIES
                       LABELS "experiments;cli")
endforeach()

# armtwin broad: every filter side by side on the six trials; the JSON holds each trial's robust
# default, the paper's algorithm, Madgwick and VQF, and the paper's algorithm fails trial 15
# (77 deg, docs/fusion.md) where the robust default stays under 10 deg.
set(broad_json ${CMAKE_CURRENT_BINARY_DIR}/broad.json)
add_test(NAME Cli.GivenTheShippedTrialsWhenBroadRunsThenEveryFilterIsScoredSideBySide
         COMMAND sh -c "set -e; \"$0\" broad --data \"$1\" --json \"$2\" | tee \"$2.txt\"; grep -q '^mean ' \"$2.txt\"; /usr/bin/python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert len(j) == 6; t=j[\"15_undisturbed_fast_translation_A.csv\"]; assert t[\"paper_algorithm\"][\"after_correction_mahony_ekf\"][\"total_rms_deg\"] > 50; assert t[\"default_params\"][\"after_correction_mahony_ekf\"][\"total_rms_deg\"] < 10; assert all(k in v for v in j.values() for k in (\"madgwick\", \"vqf\", \"paper_algorithm\"))' \"$2\""
                 $<TARGET_FILE:armtwin> ${CMAKE_BINARY_DIR}/data/broad ${broad_json}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenTheShippedTrialsWhenBroadRunsThenEveryFilterIsScoredSideBySide PROPERTIES
                     LABELS "experiments;cli")

# A fusion file no filter can run with: exit 2 naming the file, line and key, before any log runs.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_fusion.toml "[fusion]\nkp = 0.5\nmag_dip_tol = \"-3 deg\"\n")
add_test(NAME Cli.GivenLogWithANegativeToleranceInItsFusionFileThenExit2NamingFileLineAndKey
         COMMAND sh -c "out=$(\"$0\" log \"$1\" --fusion \"$2\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q -- \"bad_fusion.toml:3:15: key 'fusion.mag_dip_tol': must be above 0\""
                 $<TARGET_FILE:armtwin> ${CMAKE_BINARY_DIR}/data/broad/02_undisturbed_slow_rotation_B.csv
                 ${CMAKE_CURRENT_BINARY_DIR}/bad_fusion.toml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenLogWithANegativeToleranceInItsFusionFileThenExit2NamingFileLineAndKey PROPERTIES
                     LABELS "experiments;cli")

# Tables of bad inputs, each run through the real executable (bad_input.hpp): scenario files and
# `check`/`run`; logs, gates and options; URDFs; usage errors of the command line.
foreach(t bad_input_scenario_test bad_input_logs_test bad_input_urdf_test bad_input_usage_test)
  armtwin_add_test(NAME ${t} SOURCES ${t}.cpp LABELS experiments cli)
  add_dependencies(${t} armtwin)
  target_compile_definitions(${t} PRIVATE
    ARMTWIN_BAD_INPUT_EXE="$<TARGET_FILE:armtwin>"
    ARMTWIN_BAD_INPUT_DATA="${CMAKE_BINARY_DIR}/data/broad"
    ARMTWIN_BAD_INPUT_MODELS="${PROJECT_SOURCE_DIR}/models")
endforeach()

# `armtwin --version`: the project's version and the git revision the build was made from
# (`git describe --always --dirty`, "unknown" without git), exit 0. The revision is the one of the
# last build, so it is checked to name a commit of the repository, not to equal today's HEAD.
add_test(NAME Cli.GivenVersionFlagWhenRunThenProjectVersionAndGitRevisionAndExit0
         COMMAND sh -c "out=$(\"$0\" --version); rc=$?; echo \"$out\"; test $rc -eq 0 || exit 1; rev=$(echo \"$out\" | sed -n \"s/^armtwin $1 (git \\(.*\\))$/\\1/p\"); test -n \"$rev\" || exit 1; if git -C \"$2\" rev-parse HEAD >/dev/null 2>&1; then git -C \"$2\" rev-parse -q --verify \"\${rev%-dirty}^{commit}\" >/dev/null; else test \"$rev\" = unknown; fi"
                 $<TARGET_FILE:armtwin> ${PROJECT_VERSION} ${PROJECT_SOURCE_DIR})
set_tests_properties(Cli.GivenVersionFlagWhenRunThenProjectVersionAndGitRevisionAndExit0 PROPERTIES
                     LABELS "experiments;cli")

# A usage error goes to stderr alone (stdout stays empty, for scripts) and exits 2.
add_test(NAME Cli.GivenAnUnknownOptionWhenParsedThenTheMessageIsOnStderrAndExit2
         COMMAND sh -c "err=$(\"$0\" check --bogus x 2>&1 >/dev/null); out=$(\"$0\" check --bogus x 2>/dev/null); \"$0\" check --bogus x >/dev/null 2>&1; rc=$?; echo \"$err\"; test $rc -eq 2 && test -z \"$out\" && echo \"$err\" | grep -q -- '--bogus'"
                 $<TARGET_FILE:armtwin>)
set_tests_properties(Cli.GivenAnUnknownOptionWhenParsedThenTheMessageIsOnStderrAndExit2 PROPERTIES
                     LABELS "experiments;cli")
