// Bad scenario files through `armtwin check` and `armtwin run`: each is a clear error naming the
// file, line and key with exit 2, or a correct result; never a silent wrong one.
#include "tests/experiments/cli/bad_input.hpp"

namespace armtwin::test {
namespace {

const char* const kHold = R"([scenario]
name = "rest"
seed = 1
[truth]
scene = "arm"
[motion]
kind = "hold"
)";

// An arm scenario: lines 1-5 are [scenario] and [truth], then `truth` (its own lines), then a
// 2 s hold (3 lines), then `rest`. Without `truth` the hold is lines 6-8 and `rest` starts at
// line 9.
std::string arm(const std::string& truth, const std::string& rest = "") {
  return "[scenario]\nname = \"t\"\nseed = 1\n[truth]\nscene = \"arm\"\n" + truth +
         "[motion]\nkind = \"hold\"\nduration = \"2 s\"\n" + rest;
}

// [scenario] with `meta` as its line 2, an arm, and `motion` from line 6 ([motion] is line 5).
std::string meta(const std::string& meta_line, const std::string& motion) {
  return "[scenario]\n" + meta_line + "[truth]\nscene = \"arm\"\n[motion]\n" + motion;
}

// The rig, lines 1-4, then `truth`, then a swing: [motion], its kind, then `swing`.
std::string rig(const std::string& truth,
                const std::string& swing = "cycles = 1\nlead_in = \"1 s\"\n") {
  return "[scenario]\nname = \"r\"\n[truth]\nscene = \"rig\"\n" + truth +
         "[motion]\nkind = \"rig_swing\"\n" + swing;
}

// Enough "../" to climb from any working directory to /, so "out/<name>" lands at an absolute
// path inside the case's directory when the name escapes out/.
std::string to_root() {
  std::string s;
  for (int i = 0; i < 40; ++i) s += "../";
  return s;
}

using Files = std::vector<std::pair<std::string, std::string>>;
Files bad(const std::string& text) {
  return {{"bad.toml", text}};
}
// An arm scenario whose [sensors] file is imu.yaml beside it: three of Kalibr's four figures on
// lines 1-3, then `rest` from line 4, then rostopic and update_rate.
Files kalibr(const std::string& rest) {
  return {{"bad.toml", arm("", "[sensors]\nfile = \"{dir}/imu.yaml\"\n")},
          {"imu.yaml",
           "gyroscope_noise_density: 1.87e-04\ngyroscope_random_walk: 2.66e-05\n"
           "accelerometer_noise_density: 1.86e-03\n" +
               rest + "rostopic: /imu0\nupdate_rate: 500.0\n"}};
}
const std::vector<std::string> kCheck = {"check", "{dir}/bad.toml"};
const std::vector<std::string> kRun = {"run", "{dir}/bad.toml", "-o", "{dir}/out"};

const BadInputCase kCases[] = {
    {.name = "ElbowBeyondItsLimit",
     .files = {{"bad.toml", std::string(kHold) + "duration = \"2 s\"\n[motion.joints]\n"
                                                 "elbow_flexion = \"150 deg\"\n"}},
     .args = {"check", "{dir}/bad.toml"},
     .exit_code = 2,
     .words = {"bad.toml:10:", "motion.joints.elbow_flexion"}},

    // [scenario] duration and the motion's times: within a day, positive where a length.
    {.name = "ScenarioDurationHuge",
     .files = bad(meta("duration = \"1e308 s\"\n", "kind = \"hold\"\nduration = \"2 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:2:", "key 'scenario.duration'", "longer than a run may last", "86400 s"}},
    {.name = "ScenarioDurationHugeIsNotRun",
     .files = bad(meta("duration = \"1e308 s\"\n", "kind = \"hold\"\nduration = \"2 s\"\n")),
     .args = kRun,
     .words = {"bad.toml:2:", "key 'scenario.duration'", "longer than a run may last"},
     .absent = {"out"}},
    {.name = "ScenarioDurationNegative",
     .files = bad(meta("duration = \"-1 s\"\n", "kind = \"hold\"\nduration = \"2 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:2:", "key 'scenario.duration'", "must not be negative"}},
    {.name = "ScenarioDurationBelowOneSample",
     .files = bad(meta("duration = \"0.1 ms\"\n", "kind = \"hold\"\nduration = \"2 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:2:", "key 'scenario.duration'", "shorter than one truth sample"}},
    {.name = "ScenarioDurationEndsBeforeTheCalibration",
     .files = bad(meta("duration = \"0.5 s\"\n", "kind = \"hold\"\nduration = \"2 s\"\n")),
     .args = kRun,
     .words = {"bad.toml:2:", "key 'scenario.duration'",
               "before the nodes have booted and "
               "calibrated",
               "nothing would be scored"},
     .absent = {"out"}},
    {.name = "MotionDurationHuge",
     .files = bad(meta("name = \"t\"\n", "kind = \"hold\"\nduration = \"1e308 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:7:", "key 'motion.duration'", "longer than a run may last"}},
    {.name = "MotionDurationHugeIsNotRun",
     .files = bad(meta("name = \"t\"\n", "kind = \"rest\"\nduration = \"1e308 s\"\n")),
     .args = kRun,
     .words = {"bad.toml:7:", "key 'motion.duration'", "longer than a run may last"},
     .absent = {"out"}},
    {.name = "MotionDurationZero",
     .files = bad(meta("name = \"t\"\n", "kind = \"hold\"\nduration = \"0 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:7:", "key 'motion.duration'", "must be positive"}},
    {.name = "MotionHoldBeforeHuge",
     .files = bad(meta("name = \"t\"\n",
                       "kind = \"elbow_ramp\"\nrate = \"10 deg/s\"\nhold_before = \"1e308 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:8:", "key 'motion.hold_before'", "longer than a run may last"}},
    {.name = "MotionRampSoSlowItOutlastsADay",
     .files = bad(meta("name = \"t\"\n", "kind = \"elbow_ramp\"\nrate = \"1e-9 deg/s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:5:", "key 'motion'", "the motion lasts", "longer than a run may last"}},
    {.name = "MotionRandomLeadInHuge",
     .files = bad(meta("name = \"t\"\n",
                       "kind = \"random\"\nduration = \"5 s\"\nlead_in = \"1e300 min\"\n")),
     .args = kCheck,
     .words = {"bad.toml:8:", "key 'motion.lead_in'", "longer than a run may last"}},
    {.name = "MotionRandomComponentsBeyondTheGenerator",
     .files = bad(meta("name = \"t\"\n",
                       "kind = \"random\"\nduration = \"5 s\"\nlead_in = \"1.5 s\"\n"
                       "components = 40\n")),
     .args = kCheck,
     .words = {"bad.toml:9:", "key 'motion.components'", "must be in 1..32, got 40"}},
    {.name = "MotionRandomSeedNegative",
     .files = bad(meta("name = \"t\"\n",
                       "kind = \"random\"\nduration = \"5 s\"\nlead_in = \"1.5 s\"\nseed = -3\n")),
     .args = kCheck,
     .words = {"bad.toml:9:", "key 'motion.seed'", "must not be negative"}},
    {.name = "RigCyclesBeyondAnInt",
     .files = bad(rig("", "cycles = 10000000000\n")),
     .args = kCheck,
     .words = {"bad.toml:7:", "key 'motion.cycles'", "must be in 1..1000000"}},

    // [truth]: rate, physics step, field, controller, mounts.
    {.name = "TruthRateHuge",
     .files = bad(arm("rate = \"1e9 Hz\"\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.rate'",
               "physics step 0.25 ms must divide the output "
               "period"}},
    {.name = "TruthRateHugeIsNotRun",
     .files = bad(arm("rate = \"1e9 Hz\"\n")),
     .args = kRun,
     .words = {"bad.toml:6:", "key 'truth.rate'"},
     .absent = {"out"}},
    {.name = "TruthRateNotWholeNanoseconds",
     .files = bad(arm("rate = \"999 Hz\"\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.rate'", "whole number of nanoseconds"}},
    {.name = "TruthRateNegative",
     .files = bad(arm("rate = \"-1000 Hz\"\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.rate'", "must be positive"}},
    {.name = "TruthPhysicsDtNegative",
     .files = bad(arm("physics_dt = \"-1 ms\"\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.physics_dt'", "must be positive"}},
    {.name = "TruthPhysicsDtZero",
     .files = bad(arm("physics_dt = \"0 s\"\n")),
     .args = kRun,
     .words = {"bad.toml:6:", "key 'truth.physics_dt'", "must be positive"},
     .absent = {"out"}},
    {.name = "TruthPhysicsDtNotDividingThePeriod",
     .files = bad(arm("physics_dt = \"0.3 ms\"\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.physics_dt'", "must divide the output period"}},
    {.name = "TruthFieldOverflowsAfterTheUnit",
     .files = bad(arm("field_W = [\"1e307 G\", \"0 uT\", \"0 uT\"]\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.field_W'", "\"1e307 G\" is out of range"}},
    {.name = "TruthFieldOverflowIsNotRun",
     .files = bad(arm("field_W = [\"0 uT\", \"1e307 G\", \"0 uT\"]\n")),
     .args = kRun,
     .words = {"bad.toml:6:", "key 'truth.field_W'", "out of range"},
     .absent = {"out"}},
    {.name = "TruthFieldNoEarthField",
     .files = bad(arm("field_W = [\"20 mT\", \"0 uT\", \"0 uT\"]\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.field_W'", "is no Earth field"}},
    {.name = "TruthFieldNan",
     .files = bad(arm("field_W = [\"nan uT\", \"0 uT\", \"0 uT\"]\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.field_W'", "expected a number"}},
    {.name = "TruthControlBandwidthNegative",
     .files = bad(arm("control_bandwidth = \"-20 Hz\"\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.control_bandwidth'", "must be positive"}},
    {.name = "TruthControlBandwidthUnstable",
     .files = bad(arm("control_bandwidth = \"1 kHz\"\n")),
     .args = kRun,
     .words = {"bad.toml:6:", "key 'truth.control_bandwidth'", "not stable"},
     .absent = {"out"}},
    {.name = "TruthMountOffsetOffTheArm",
     .files = bad(arm("[truth.mount.forearm]\noffset = [\"1e6 m\", \"0 m\", \"0 m\"]\n")),
     .args = kCheck,
     .words = {"bad.toml:7:", "key 'truth.mount.forearm.offset'",
               "puts the node off the "
               "segment"}},
    {.name = "TruthMountProximalOffsetBeyondTheSegment",
     .files = bad(arm("[truth.mount.upper_arm]\nproximal_offset = \"2 m\"\n")),
     .args = kCheck,
     .words = {"bad.toml:7:", "key 'truth.mount.upper_arm.proximal_offset'",
               "does not lie on the segment"}},
    {.name = "TruthMountProximalOffsetOnTheRig",
     .files = bad(rig("[truth.mount.forearm]\nproximal_offset = \"3 cm\"\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.mount.forearm.proximal_offset'",
               "no meaning on the rig"}},
    {.name = "TruthMountMisalignmentBeyondAHalfTurn",
     .files = bad(arm("[truth.mount.forearm]\nmisalignment_rpy = [\"1e300 deg\", \"0 deg\", "
                      "\"0 deg\"]\n")),
     .args = kCheck,
     .words = {"bad.toml:7:", "key 'truth.mount.forearm.misalignment_rpy'", "[-180 deg, 180 deg]"}},
    {.name = "TruthRigMicrostepsWrappingAnInt",
     .files = bad(rig("[truth.rig.stepper]\nmicrosteps = 4294967312\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.rig.stepper.microsteps'", "must be in 1..256"}},
    {.name = "TruthRigPlatformMassNegative",
     .files = bad(rig("[truth.rig]\nplatform_mass = \"-1 kg\"\n")),
     .args = kCheck,
     .words = {"bad.toml:6:", "key 'truth.rig.platform_mass'", "must be positive"}},

    // [scenario] name: one plain directory name inside out/.
    {.name = "NameEscapesTheOutputDirectory",
     .files = bad(meta("name = \"" + to_root() + "{dir}/escaped_run\"\n",
                       "kind = \"hold\"\nduration = \"2 s\"\n")),
     .args = {"run", "{dir}/bad.toml"},
     .words = {"bad.toml:2:", "key 'scenario.name'", "holds a path separator"},
     .absent = {"escaped_run"}},
    {.name = "NameUpOneLevel",
     .files = bad(meta("name = \"..\"\n", "kind = \"hold\"\nduration = \"2 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:2:", "key 'scenario.name'", "is not a name"}},
    {.name = "NameEmpty",
     .files = bad(meta("name = \"\"\n", "kind = \"hold\"\nduration = \"2 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:2:", "key 'scenario.name'", "must not be empty"}},

    // [fusion]: finite, in a float's range, physical; checked by `check` as by `run`.
    {.name = "FusionKpNan",
     .files = bad(arm("", "[fusion]\nkp = nan\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'fusion.kp'", "must be a finite number"}},
    {.name = "FusionKpInfIsNotRun",
     .files = bad(arm("", "[fusion]\nkp = inf\n")),
     .args = kRun,
     .words = {"bad.toml:10:", "key 'fusion.kp'", "must be a finite number"},
     .absent = {"out"}},
    {.name = "FusionKpBeyondAFloat",
     .files = bad(arm("", "[fusion]\nkp = 1e300\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'fusion.kp'", "within a float's range"}},
    {.name = "FusionKpAboveTheLoopRate",
     .files = bad(arm("", "[fusion]\nkp = 1e30\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'fusion.kp'", "must be at most 1000"}},
    {.name = "FusionKiNegativeInfinity",
     .files = bad(arm("", "[fusion]\nki = -inf\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'fusion.ki'", "must be a finite number"}},
    {.name = "FusionEkfQNan",
     .files = bad(arm("", "[fusion]\nekf_q = [nan, nan, nan]\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'fusion.ekf_q'", "finite"}},
    {.name = "FusionEkfR0BeyondAFloat",
     .files = bad(arm("", "[fusion]\nekf_r0 = [1e300, 1e-4, 1e-4]\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'fusion.ekf_r0'", "must be finite numbers"}},
    {.name = "FusionCalibrationHuge",
     .files = bad(arm("", "[fusion]\ncalibration = \"1e308 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'fusion.calibration'", "longer than a run may last"}},
    {.name = "FusionCalibrationOutlastsTheRun",
     .files = bad(arm("", "[fusion]\ncalibration = \"5 s\"\n")),
     .args = kRun,
     .words = {"bad.toml:10:", "key 'fusion.calibration'", "nothing would be scored"},
     .absent = {"out"}},
    {.name = "FusionDeclinationBeyondAHalfTurn",
     .files = bad(arm("", "[fusion]\ndeclination = \"1e308 deg\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'fusion.declination'", "[-180 deg, 180 deg]"}},
    {.name = "FusionUnknownKey",
     .files = bad(arm("", "[fusion]\nkpp = 1\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'fusion.kpp'", "unknown key"}},

    // [sensors], [scoring], [clocks], [wear], [disturbances]: lines kept, read by `check`.
    {.name = "SensorsNegativeNoise",
     .files = bad(arm("", "[sensors.icm20602.gyro]\nnoise_density = \"-1 dps/sqrtHz\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'sensors.icm20602.gyro.noise_density'", "must be >= 0"}},
    {.name = "SensorsUnknownNodeKey",
     .files = bad(arm("", "[sensors.forearm]\nmag_atached = false\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'sensors.forearm.mag_atached'", "unknown key"}},
    {.name = "SensorsHardIronOverflowsAfterTheUnit",
     .files = bad(arm("", "[sensors.ak8975]\nhard_iron = [\"1e307 G\", \"0 uT\", \"0 uT\"]\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'sensors.ak8975.hard_iron'", "out of range"}},
    // [sensors] file as Kalibr's imu.yaml (sim/sensors/kalibr_yaml.hpp): read, run, errors in it.
    {.name = "SensorsKalibrYamlChecks",
     .files = kalibr("accelerometer_random_walk: 4.33e-04\n"),
     .args = kCheck,
     .exit_code = 0,
     .words = {"ok      {dir}/bad.toml (t)"}},
    {.name = "SensorsKalibrYamlRuns",
     .files = kalibr("accelerometer_random_walk: 4.33e-04\n"),
     .args = kRun,
     .exit_code = 0,
     .words = {"roll"}},
    {.name = "SensorsKalibrYamlUnknownKey",
     .files = kalibr("accelerometer_random_walk: 4.33e-04\naccelerometer_bias: 0.1\n"),
     .args = kCheck,
     .words = {"imu.yaml:5:1:", "key 'accelerometer_bias'", "unknown key"}},
    {.name = "SensorsKalibrYamlUnknownKeyIsNotRun",
     .files = kalibr("accelerometer_random_walk: 4.33e-04\naccelerometer_bias: 0.1\n"),
     .args = kRun,
     .words = {"imu.yaml:5:1:", "key 'accelerometer_bias'", "unknown key"},
     .absent = {"out"}},
    {.name = "SensorsKalibrYamlNegative",
     .files = kalibr("accelerometer_random_walk: -4.33e-04\n"),
     .args = kCheck,
     .words = {"imu.yaml:4:28:", "key 'accelerometer_random_walk'", "must be >= 0"}},
    {.name = "SensorsKalibrYamlQuoted",
     .files = kalibr("accelerometer_random_walk: \"4.33e-04\"\n"),
     .args = kCheck,
     .words = {"imu.yaml:4:28:", "key 'accelerometer_random_walk'", "expected a plain number"}},
    {.name = "SensorsKalibrYamlMissing",
     .files = kalibr(""),
     .args = kCheck,
     .words = {"imu.yaml:1:1:", "key 'accelerometer_random_walk'", "missing"}},
    {.name = "SensorsKalibrYamlMalformed",
     .files = kalibr("accelerometer_random_walk: [4.33e-04\n"),
     .args = kCheck,
     .words = {"imu.yaml:5:", "YAML: "}},
    {.name = "ScoringWindowReversed",
     .files = bad(arm("", "[scoring]\nwindow = [\"3 s\", \"1 s\"]\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'scoring.window'", "the end must come after the beginning"}},
    {.name = "ScoringWindowAfterTheRun",
     .files = bad(arm("", "[scoring]\nwindow = [\"10 s\", \"15 s\"]\n")),
     .args = kRun,
     .words = {"bad.toml:10:", "key 'scoring.window'", "nothing would be scored"},
     .absent = {"out"}},
    {.name = "ScoringSettleBandNegative",
     .files = bad(arm("", "[scoring]\nsettle_band = \"-1 deg\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'scoring.settle_band'", "must be in (0 deg, 90 deg]"}},
    {.name = "ClocksPpmBeyondTenPercent",
     .files = bad(arm("", "[clocks]\nmaster_ppm = 1e6\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'clocks.master_ppm'", "+-100000 ppm"}},
    {.name = "ClocksPpmNan",
     .files = bad(arm("", "[clocks]\nslave_ppm = nan\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'clocks.slave_ppm'", "must be a finite number"}},
    {.name = "ClocksOffsetHuge",
     .files = bad(arm("", "[clocks]\nslave_offset = \"1e308 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'clocks.slave_offset'", "longer than a run may last"}},
    {.name = "WearTableTimeShorterThanTheCalibration",
     .files = bad(arm("", "[wear]\ntable_time = \"0.5 s\"\ndon_time = \"0.5 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'wear.table_time'",
               "must cover the boot and the [fusion] "
               "calibration period"}},
    {.name = "WearSlipAfterTheRun",
     .files = bad(arm("",
                      "[wear]\ncalibration = \"in_place\"\n[[wear.slip]]\nat = \"30 s\"\n"
                      "angle = \"2 deg\"\n")),
     .args = kCheck,
     .words = {"bad.toml:12:", "key 'wear.slip[0].at'", "the slip would never happen"}},
    {.name = "TappingStartsAfterTheRun",
     .files = bad(arm("", "[disturbances.tapping]\nstart = \"30 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'disturbances.tapping.start'", "would never act"}},
    {.name = "TappingDurationHuge",
     .files = bad(arm("", "[disturbances.tapping]\nduration = \"1e308 s\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'disturbances.tapping.duration'",
               "longer than a run may last"}},
    {.name = "TappingRateSoHighTheTapsMerge",
     .files = bad(arm("", "[disturbances.tapping]\nrate = \"1e9 Hz\"\n")),
     .args = kRun,
     .words = {"bad.toml:10:", "key 'disturbances.tapping.rate'", "would overlap"},
     .absent = {"out"}},
    {.name = "TappingShorterThanTwoTruthSamples",
     .files = bad(arm("", "[disturbances.tapping]\nduration = \"0.5 ms\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'disturbances.tapping.duration'", "the tap would be missed"}},
    {.name = "VibrationAboveTheTruthNyquist",
     .files = bad(arm("", "[disturbances.vibration]\nfrequency = \"1e9 Hz\"\n")),
     .args = kRun,
     .words = {"bad.toml:10:", "key 'disturbances.vibration.frequency'", "would alias"},
     .absent = {"out"}},
    {.name = "VibrationHarmonicAboveTheTruthNyquist",
     .files = bad(arm("",
                      "[disturbances.vibration]\nfrequency = \"200 Hz\"\n"
                      "harmonics = [\"50 %\", \"20 %\"]\n")),
     .args = kCheck,
     .words = {"bad.toml:11:", "key 'disturbances.vibration.harmonics'", "600 Hz", "would alias"}},
    {.name = "WearSlipRateNoCreep",
     .files = bad(arm("", "[wear]\nslip_rate = \"1e9 deg/s\"\n")),
     .args = kRun,
     .words = {"bad.toml:10:", "key 'wear.slip_rate'", "within +-10 deg/s"},
     .absent = {"out"}},
    {.name = "WearMisalignmentSpreadBeyondAHalfTurn",
     .files = bad(arm("", "[wear]\nmisalignment_std = \"1e9 deg\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'wear.misalignment_std'", "at most 180 deg"}},
    {.name = "ClocksSyncRateTiny",
     .files = bad(arm("", "[clocks]\nsync_rate = \"1e-300 Hz\"\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'clocks.sync_rate'", "at least once a day"}},
    {.name = "VibrationAxisNan",
     .files = bad(arm("", "[disturbances.vibration]\naccel_axis = [nan, 0, 1]\n")),
     .args = kCheck,
     .words = {"bad.toml:10:", "key 'disturbances.vibration.accel_axis'", "finite number"}},

    // `check` itself: exit 2, directories, missing files.
    {.name = "CheckADirectory",
     .files = {{"dir/a.toml", meta("name = \"a\"\n", "kind = \"hold\"\nduration = \"2 s\"\n")},
               {"dir/b.toml", arm("", "[fusion]\nkp = nan\n")},
               {"dir/notes.txt", "not a scenario"}},
     .args = {"check", "{dir}/dir"},
     .words = {"ok      {dir}/dir/a.toml (a)", "invalid {dir}/dir/b.toml:10:", "fusion.kp"}},
    {.name = "CheckADirectoryWithoutScenarios",
     .files = {{"dir/notes.txt", "not a scenario"}},
     .args = {"check", "{dir}/dir"},
     .words = {"{dir}/dir: a directory with no scenario files (*.toml)"}},
    {.name = "CheckAMissingFile",
     .args = {"check", "{dir}/nope.toml"},
     .words = {"nope.toml", "no such scenario file"}},
};

TEST_P(BadInput, GivenABadScenarioWhenArmtwinReadsItThenAClearErrorAndExitCode) {
  check_bad_input(GetParam());
}
INSTANTIATE_TEST_SUITE_P(Scenario, BadInput, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace armtwin::test
