// Bad logs, gates files and options: each is a clear error naming the file, line and key with
// exit 2, or a correct result; never a silent wrong one.
#include "tests/experiments/cli/bad_input.hpp"

#include <algorithm>
#include <functional>
#include <sstream>

namespace armtwin::test {
namespace {

using Files = std::vector<std::pair<std::string, std::string>>;

// ---- Logs ------------------------------------------------------------------------------------
// A BROAD-layout CSV of `rows` rows at 100 Hz, the sensor at rest in the reference's identity
// pose (gravity up the z axis, the field north and down), every row scored. Row k (from 0) is
// line k + 2; `edit` changes the cells of a row: 0 t_s, 1-3 gyr, 4-6 acc, 7-9 mag, 10-13 ref_q,
// 14 movement.
const char* const kLogHeader =
    "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,ref_qw,ref_qx,ref_qy,ref_qz,"
    "movement\n";
std::string log_csv(int rows = 50,
                    const std::function<void(int, std::vector<std::string>&)>& edit = {}) {
  std::ostringstream s;
  s << kLogHeader;
  for (int k = 0; k < rows; ++k) {
    std::vector<std::string> c = {std::to_string(k * 0.01), "0", "0", "0", "0", "0", "9.81",
                                  "0", "20", "-40", "1", "0", "0", "0", "1"};
    if (edit) edit(k, c);
    for (size_t i = 0; i < c.size(); ++i) s << (i ? "," : "") << c[i];
    s << "\n";
  }
  return s.str();
}
// One cell of one row changed.
std::string log_cell(int row, int col, const std::string& value) {
  return log_csv(50, [&](int k, std::vector<std::string>& c) {
    if (k == row) c[static_cast<size_t>(col)] = value;
  });
}
Files log_file(const std::string& text) { return {{"log.csv", text}}; }
const std::vector<std::string> kLog = {"log", "{dir}/log.csv"};
// The shipped trial with a format file.
std::vector<std::string> with_format() {
  return {"log", "{data}/02_undisturbed_slow_rotation_B.csv", "--format", "{dir}/format.toml"};
}
Files format_file(const std::string& text) { return {{"format.toml", text}}; }

// ---- Gates -----------------------------------------------------------------------------------
// One gate on the shipped static gate scenario: `metric` on line 3, `threshold` on line 4.
std::string gate(const std::string& metric, const std::string& threshold,
                 const std::string& scenario = "gate_static") {
  return "[[gate]]\nscenario = \"" + std::string(ARMTWIN_BAD_INPUT_MODELS) +
         "/../experiments/gates/scenarios/" + scenario + ".toml\"\nmetric = \"" + metric +
         "\"\nthreshold = " + threshold + "\n";
}
Files gates_file(const std::string& text) { return {{"g.toml", text}}; }
const std::vector<std::string> kGates = {"gates", "{dir}/g.toml", "-q"};
const char* const kRms = "/nodes/forearm/after/total/rms_deg";
// The project's gates with a [fusion] file: every gate's run must refuse it before running.
std::vector<std::string> gates_fusion() {
  return {"gates", std::string(ARMTWIN_BAD_INPUT_MODELS) + "/../experiments/gates/paper.toml",
          "--fusion", "{dir}/fusion.toml", "-q"};
}
Files fusion_file(const std::string& line) { return {{"fusion.toml", "[fusion]\n" + line + "\n"}}; }

const BadInputCase kCases[] = {
    // ---- armtwin log: options ----
    {.name = "LogGainNotANumber",
     .args = {"log", "{data}/02_undisturbed_slow_rotation_B.csv", "--kp", "nan"},
     .exit_code = 2,
     .words = {"--kp: a finite gain >= 0 is needed"}},
    {.name = "LogGainNegative",
     .args = {"log", "{data}/02_undisturbed_slow_rotation_B.csv", "--kp", "-5"},
     .exit_code = 2,
     .words = {"--kp: a finite gain >= 0 is needed"}},
    {.name = "LogIntegralGainInfinite",
     .args = {"log", "{data}/02_undisturbed_slow_rotation_B.csv", "--ki", "inf"},
     .exit_code = 2,
     .words = {"--ki: a finite gain >= 0 is needed"}},
    {.name = "LogAlgorithmUnknown",
     .args = {"log", "{data}/02_undisturbed_slow_rotation_B.csv", "--algorithm", "kalman"},
     .exit_code = 2,
     .words = {"algorithm 'kalman'", "mahony_ekf, mahony, madgwick or vqf"}},
    {.name = "LogFusionFileGainNan",
     .files = fusion_file("kp = nan"),
     .args = {"log", "{data}/02_undisturbed_slow_rotation_B.csv", "--fusion", "{dir}/fusion.toml"},
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.kp", "finite"}},
    {.name = "LogFolderWithoutTrials",
     .files = {{"empty/readme.txt", "no logs here\n"}},
     .args = {"log", "{dir}/empty"},
     .exit_code = 2,
     .words = {"{dir}/empty: no trials"}},

    // ---- armtwin log: format files ----
    {.name = "LogFormatAxesNotARotation",
     .files = format_file("[frame]\naxes = [\"+x\", \"+x\", \"+z\"]\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'frame.axes'", "exactly once"}},
    {.name = "LogFormatAxesReflection",
     .files = format_file("[frame]\naxes = [\"+x\", \"+y\", \"-z\"]\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'frame.axes'", "reflection"}},
    {.name = "LogFormatAxesTwoOnly",
     .files = format_file("[frame]\naxes = [\"+x\", \"+y\"]\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'frame.axes'", "expected three"}},
    {.name = "LogFormatGyroUnitZero",
     .files = format_file("[units]\ngyro = \"0 deg/s\"\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'units.gyro'", "positive quantity"}},
    {.name = "LogFormatTimeUnitZero",
     .files = format_file("[units]\ntime = \"0 s\"\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'units.time'", "positive quantity"}},
    {.name = "LogFormatGyroUnitHuge",
     .files = format_file("[units]\ngyro = \"1e300 deg/s\"\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'units.gyro'", "1e-9 to 1e9"}},
    {.name = "LogFormatMagUnitDenormal",
     .files = format_file("[units]\nmag = \"1e-320 uT\"\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'units.mag'"}},
    {.name = "LogFormatTimeUnitNotATime",
     .files = format_file("[units]\ntime = \"1 m\"\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'units.time'"}},
    {.name = "LogFormatGyroColumnTwice",
     .files = format_file("[columns]\ngyro = [\"gyr_x\", \"gyr_x\", \"gyr_z\"]\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'columns.gyro'", "'gyr_x' is named twice"}},
    {.name = "LogFormatGyroReadsTheAccelerometer",
     .files = format_file("[columns]\ngyro = [\"acc_x\", \"acc_y\", \"acc_z\"]\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'columns.gyro'", "also in columns.accel"}},
    {.name = "LogFormatScoredIsADataColumn",
     .files = format_file("[columns]\nscored = \"acc_x\"\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'columns.scored'", "named twice"}},
    {.name = "LogFormatTimeColumnEmpty",
     .files = format_file("[columns]\ntime = \"\"\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'columns.time'", "must name the time column"}},
    {.name = "LogFormatReferenceThreeNames",
     .files = format_file("[columns]\nreference = [\"ref_qw\", \"ref_qx\", \"ref_qy\"]\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'columns.reference'", "expected 4"}},
    {.name = "LogFormatUnknownTable",
     .files = format_file("[frames]\naxes = [\"+x\", \"+y\", \"+z\"]\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:1:", "key 'frames'", "unknown key"}},
    {.name = "LogFormatWorldUnknown",
     .files = format_file("[frame]\nreference_world = \"NWU\"\n"),
     .args = with_format(),
     .exit_code = 2,
     .words = {"{dir}/format.toml:2:", "key 'frame.reference_world'"}},

    // ---- armtwin log: rows ----
    {.name = "LogTimeJumps1e12Seconds",
     .files = log_file(log_csv(50, [](int k, std::vector<std::string>& c) {
       if (k >= 20) c[0] = std::to_string(1e12 + k * 0.01);
     })),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:22: column 't_s': time jumps by"}},
    {.name = "LogTimeGoesBack",
     .files = log_file(log_cell(10, 0, "0.0")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:12: column 't_s': time does not increase"}},
    {.name = "LogTimeNan",
     .files = log_file(log_cell(10, 0, "nan")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:12: column 't_s'", "finite"}},
    {.name = "LogRateOfAGigahertz",
     .files = log_file(log_csv(50, [](int k, std::vector<std::string>& c) {
       std::ostringstream t;
       t.precision(12);
       t << k * 1e-9;
       c[0] = t.str();
     })),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:51: column 't_s'", "rows per second", "units.time"}},
    {.name = "LogAccelerometerAllZero",
     .files = log_file(log_csv(50, [](int, std::vector<std::string>& c) { c[6] = "0"; })),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv: the filter never started", "all-zero"}},
    {.name = "LogAccelerometerNanNamesAccX",
     .files = log_file(log_cell(10, 4, "nan")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:12: column 'acc_x': accelerometer values must be finite"}},
    {.name = "LogGyroNanNamesGyrZ",
     .files = log_file(log_cell(10, 3, "nan")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:12: column 'gyr_z': gyroscope values must be finite"}},
    {.name = "LogGyroBeyondAnyGyro",
     .files = log_file(log_cell(10, 1, "1e30")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:12: column 'gyr_x': angular rate 1e+30 rad/s beyond +-350"}},
    {.name = "LogAccelerometerBeyondAnyAccelerometer",
     .files = log_file(log_cell(10, 5, "-2e4")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:12: column 'acc_y': specific force -20000 m/s^2"}},
    {.name = "LogMagnetometerInfinite",
     .files = log_file(log_cell(10, 9, "inf")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:12: column 'mag_z': magnetic field inf uT"}},
    {.name = "LogMagnetometerNanIsNoReading",
     .files = log_file(log_cell(10, 7, "nan")),
     .args = kLog,
     .exit_code = 0,
     .words = {"log.csv", "mean"}},
    {.name = "LogCellNotANumber",
     .files = log_file(log_cell(3, 2, "zero")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:5: column 'gyr_y': \"zero\" is not a number"}},
    {.name = "LogCellEmpty",
     .files = log_file(log_cell(3, 5, "")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:5: column 'acc_y': \"\" is not a number"}},
    {.name = "LogRowShort",
     .files = log_file(std::string(kLogHeader) + "0,0,0,0,0,0,9.81,0,20,-40,1,0,0,0,1\n" +
                       "0.01,0,0,0,0,0,9.81\n"),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:3:", "row has 7 cells, the header 15"}},
    {.name = "LogScoredFlagNan",
     .files = log_file(log_cell(10, 14, "nan")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:12: column 'movement'", "finite"}},
    {.name = "LogReferenceNotAUnitQuaternion",
     .files = log_file(log_cell(10, 10, "0.3")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:12: column 'ref_qw': reference quaternion of norm 0.3", "too short"}},
    {.name = "LogReferenceAllZeroIsNoReference",
     .files = log_file(log_csv(50, [](int k, std::vector<std::string>& c) {
       if (k == 10) c[10] = "0";
     })),
     .args = kLog,
     .exit_code = 0,
     .words = {"log.csv", "mean"}},
    {.name = "LogNoRowHasAReference",
     .files = log_file(log_csv(50, [](int, std::vector<std::string>& c) {
       for (int i = 10; i < 14; ++i) c[static_cast<size_t>(i)] = "nan";
     })),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv: no row scored: no row has a reference orientation"}},
    {.name = "LogNoRowMarkedScored",
     .files = log_file(log_csv(50, [](int, std::vector<std::string>& c) { c[14] = "0"; })),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv: no row scored", "'movement' = 0"}},
    {.name = "LogWithoutReferenceColumnsHasNoMean",
     .files = {{"log.csv", log_csv()}, {"format.toml", "[columns]\nreference = []\n"}},
     .args = {"log", "{dir}/log.csv", "--format", "{dir}/format.toml", "--json", "{dir}/s.json"},
     .exit_code = 0,
     .words = {"(no reference columns)", "(nothing scored: no reference)"}},
    {.name = "LogHeaderColumnTwice",
     .files = log_file(log_csv(5, [](int, std::vector<std::string>& c) { c.push_back("0"); })
                           .replace(std::string(kLogHeader).size() - 1, 0, ",gyr_x")),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:1: column 'gyr_x': appears more than once in the header"}},
    {.name = "LogHeaderOnly",
     .files = log_file(kLogHeader),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv: fewer than two rows"}},
    {.name = "LogEmptyFile",
     .files = log_file(""),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:1: empty file"}},
    {.name = "LogColumnMissing",
     .files = log_file("t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y\n0,0,0,0,0,0\n"),
     .args = kLog,
     .exit_code = 2,
     .words = {"{dir}/log.csv:1: column 'acc_z': no such column"}},

    // ---- Gates ----
    {.name = "GateThresholdNan",
     .files = gates_file(gate(kRms, "nan")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:4:", "key 'gate[0].threshold'", "finite"}},
    {.name = "GateThresholdInfinite",
     .files = gates_file(gate(kRms, "inf")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:4:", "key 'gate[0].threshold'", "finite"}},
    {.name = "GateThresholdMinusInfinite",
     .files = gates_file(gate(kRms, "-inf")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:4:", "key 'gate[0].threshold'", "finite"}},
    {.name = "GateMetricMisspelt",
     .files = gates_file(gate("/nodes/forearm/after/total/rms_dg", "0.5")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:3:", "key 'gate[0].metric'", "no 'rms_dg' under /nodes/forearm/after/total",
               "rms_deg", "checked before any run"}},
    {.name = "GateMetricOfTheRigOnTheArm",
     .files = gates_file(gate("/rig/moves/0/forearm/after/overshoot_deg", "0.5")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:3:", "key 'gate[0].metric'", "rig scenarios only",
               "checked before any run"}},
    {.name = "GateMetricIndexNotANumber",
     .files = gates_file(gate("/rig/moves/first/forearm/after/overshoot_deg", "0.5", "gate_rig_pitch")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:3:", "'first' under /rig/moves is not an array index",
               "checked before any run"}},
    {.name = "GateMetricATable",
     .files = gates_file(gate("/nodes/forearm/after", "0.5")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:3:", "is a table of", "checked before any run"}},
    {.name = "GateMetricAString",
     .files = gates_file(gate("/scenario", "0.5")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:3:", "not a number (string)", "checked before any run"}},
    {.name = "GateMetricBadEscape",
     .files = gates_file(gate("/nodes/~2", "0.5")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:3:", "key 'gate[0].metric'", "not a JSON pointer"}},
    {.name = "GateMetricNotAPointer",
     .files = gates_file(gate("nodes/forearm", "0.5")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:3:", "key 'gate[0].metric'", "JSON pointer"}},
    // The metric exists in the schema, but the run has fewer moves: found after the run.
    {.name = "GateMetricMoveBeyondTheRun",
     .files = gates_file(gate("/rig/moves/99/forearm/after/overshoot_deg", "0.5", "gate_rig_pitch")),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:3:", "key 'gate[0].metric'", "is not a number in the metrics.json"}},
    {.name = "GateComparisonUnknown",
     .files = gates_file(gate(kRms, "0.5") + "comparison = \"=<\"\n"),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:5:", "key 'gate[0].comparison'"}},
    {.name = "GateSeedNegative",
     .files = gates_file(gate(kRms, "0.5") + "seed = -1\n"),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:5:", "key 'gate[0].seed'"}},
    {.name = "GateScenarioMissing",
     .files = gates_file("[[gate]]\nscenario = \"{dir}/none.toml\"\nmetric = \"/seed\"\nthreshold = 1\n"),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:2:", "key 'gate[0].scenario'", "no such file"}},
    {.name = "GateFileWithoutGates",
     .files = gates_file("[defaults]\n"),
     .args = kGates,
     .exit_code = 2,
     .words = {"{dir}/g.toml:", "no [[gate]] tables"}},
    // A correct gate still runs and passes: the checks refuse only what is wrong.
    {.name = "GateThatHoldsPasses",
     .files = gates_file(gate(kRms, "0.5")),
     .args = kGates,
     .exit_code = 0,
     .words = {"PASS", "1 gates: 1 passed, 0 failed"}},
    {.name = "GatesFusionGainNan",
     .files = fusion_file("kp = nan"),
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.kp", "finite"}},
    {.name = "GatesFusionGainInfinite",
     .files = fusion_file("ki = inf"),
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.ki", "finite"}},
    {.name = "GatesFusionGainNegative",
     .files = fusion_file("kp = -5.0"),
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.kp", "at least 0"}},
    {.name = "GatesFusionProcessNoiseNan",
     .files = fusion_file("ekf_q = [nan, nan, nan]"),
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.ekf_q", "finite"}},
    {.name = "GatesFusionProcessNoiseNegative",
     .files = fusion_file("ekf_q = [-1.0, 1e-6, 1e-6]"),
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.ekf_q", "positive"}},
    {.name = "GatesFusionMeasurementNoiseInfinite",
     .files = fusion_file("ekf_r0 = [inf, 1.0, 1.0]"),
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.ekf_r0", "finite"}},
    {.name = "GatesFusionMeasurementNoiseZero",
     .files = fusion_file("ekf_r0 = [0.0, 0.0, 0.0]"),
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.ekf_r0", "positive"}},
    {.name = "GatesFusionAccelGainNan",
     .files = fusion_file("r_accel_gain = nan"),
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.r_accel_gain", "finite"}},
    {.name = "GatesFusionDeadzoneNegative",
     .files = fusion_file("r_accel_deadzone = -1.0"),
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml:2:", "fusion.r_accel_deadzone", "at least 0"}},
    {.name = "GatesFusionFileMissing",
     .args = gates_fusion(),
     .exit_code = 2,
     .words = {"{dir}/fusion.toml: no such fusion file"}},
};

TEST_P(BadInput, GivenABadLogOrGateWhenArmtwinReadsItThenAClearErrorAndExitCode) {
  check_bad_input(GetParam());
}
INSTANTIATE_TEST_SUITE_P(Logs, BadInput, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace armtwin::test
