// The tuner's bound warnings: on values placed by hand against their ranges, and on a tiny tune
// whose optimum lies beyond its range (best.toml's comments and the printed summary).
#include "experiments/tuning/tune_outputs.hpp"
#include "experiments/tuning/tuner.hpp"
#include "tests/support/test_files.hpp"
#include "tuning_test_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace armtwin::experiments::tuning {
namespace {

using ::testing::HasSubstr;

TuneDefinition two_params() {
  TuneDefinition def;
  def.params.push_back({"kp", 1.0, 2.0, false});
  def.params.push_back({"ekf_r0.pitch", 1e-6, 1e-1, true});
  return def;
}

// GIVEN kp in [1, 2] (linear) and ekf_r0.pitch in [1e-6, 1e-1] (log: 5 decades in the unit cube)
// WHEN the best point lies within 1 % of the range from a limit, or just outside that band
// THEN only the first warns, naming the key, the limit's side and the range.
TEST(TuneOutputs, GivenResultsNearAndOffTheLimitsWhenCheckedThenOnlyThoseWithinOnePercentWarn) {
  const TuneDefinition def = two_params();
  // kp = 1.005: u = 0.005, on the lower limit; r0 = 0.1 / 10^0.04: u = 1 - 0.04/5 = 0.992, upper
  auto w = bound_warnings(def, {to_unit(def.params[0], 1.005),
                                to_unit(def.params[1], 0.1 / std::pow(10.0, 0.04))});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_THAT(w[0], HasSubstr("kp = 1.005 sits on the lower limit of its range [1, 2]"));
  EXPECT_THAT(w[0], HasSubstr("may lie below it"));
  EXPECT_THAT(w[1], HasSubstr("ekf_r0.pitch = "));
  EXPECT_THAT(w[1], HasSubstr("upper limit of its range [1e-06, 0.1]"));
  EXPECT_THAT(w[1], HasSubstr("may lie above it"));
  // kp = 1.02: u = 0.02; r0 = 0.1 / 10^0.1: u = 1 - 0.1/5 = 0.98: both inside the band's edge
  w = bound_warnings(def, {to_unit(def.params[0], 1.02),
                           to_unit(def.params[1], 0.1 / std::pow(10.0, 0.1))});
  EXPECT_TRUE(w.empty());
  // Exactly on the limits (a search clamped to its cube).
  w = bound_warnings(def, {1.0, 0.0});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_THAT(w[0], HasSubstr("kp = 2 sits on the upper limit"));
  EXPECT_THAT(w[1], HasSubstr("ekf_r0.pitch = 1e-06 sits on the lower limit"));
}

// GIVEN tuned keys WHEN named as output columns THEN each carries the SI unit of its field table
// (fusion/mahony_ekf_fields.hpp: kp rad/s, ki rad/s^2, ekf_q rad^2/s, ekf_r0 rad^2; the EKF's
// accelerometer gain a ratio without one).
TEST(TuneOutputs, GivenTunedKeysWhenNamedAsColumnsThenTheirUnitsAreInTheName) {
  EXPECT_EQ(param_column("kp"), "kp_rad_s");
  EXPECT_EQ(param_column("ki"), "ki_rad_s2");
  EXPECT_EQ(param_column("ekf_q"), "ekf_q_rad2_s");
  EXPECT_EQ(param_column("ekf_r0.pitch"), "ekf_r0.pitch_rad2");
  EXPECT_EQ(param_column("r_accel_gain"), "r_accel_gain");
  EXPECT_EQ(param_unit("ekf_r0.yaw"), "rad^2");
}

// The tiny tune of kp on a 45 deg elbow bend over [min, max] (a 4-point grid, then up to 16
// Nelder-Mead points), into `out`; the recorded stream is shared through `streams`.
TuneResult tune_kp(const std::string& name, double min, double max, const std::string& out,
                   const std::string& streams, std::string* printed) {
  const std::string sc =
      ::armtwin::test::write_test_file("tune_outputs_test", "bend.toml", testing::kBendScenario);
  const std::string def_path =
      ::armtwin::test::write_test_file("tune_outputs_test", name + ".toml", R"(
[tune]
name = ")" + name + R"("
seed = 3
sensitivity_points = 3
[objective]
method = "after"
total_rms = 1.0
[search]
grid = 4
max_evals = 16
[[param]]
key = "kp"
min = )" + format_number(min) + R"(
max = )" + format_number(max) + R"(
[[train]]
scenario = ")" + sc + R"("
seeds = [4]
)");
  TuneOptions o;
  o.plot = false;
  o.out_dir = out;
  o.stream_dir = streams;
  o.jobs = 2;
  ::testing::internal::CaptureStdout();
  TuneResult rep = run_tune(load_tune_definition(def_path), o);
  *printed = ::testing::internal::GetCapturedStdout();
  return rep;
}

// GIVEN a tune of kp over [0.5, 5] on an elbow bend, and a second tune just beyond its lower
// limit, over [0.05, 0.5], that finds a lower objective: the optimum lies below the first range
// WHEN the first is tuned THEN its best kp is the range's minimum, and both its printed summary
// and its best.toml say that it sits on the lower limit; its trace.csv names kp's column with
// its unit.
TEST(TuneOutputs, GivenATuneWhoseOptimumLiesBelowItsRangeWhenRunThenItWarnsOfTheLowerLimit) {
  const std::string dir = ::armtwin::test::test_dir("tune_outputs_test", true).string();
  std::string printed, printed_beyond;
  const TuneResult rep = tune_kp("in_range", 0.5, 5.0, dir + "/out", dir + "/streams", &printed);
  const TuneResult beyond =
      tune_kp("beyond", 0.05, 0.5, dir + "/beyond", dir + "/streams", &printed_beyond);
  // The premise, checked: below the range there is a better kp.
  ASSERT_LT(beyond.train_best, rep.train_best);
  ASSERT_EQ(rep.best_values.size(), 1u);
  EXPECT_LE(rep.best_values[0], 0.5 + 0.01 * 4.5);  // within 1 % of [0.5, 5] of its minimum
  ASSERT_EQ(rep.bound_warnings.size(), 1u);
  EXPECT_THAT(rep.bound_warnings[0], HasSubstr("sits on the lower limit of its range [0.5, 5]"));
  EXPECT_THAT(rep.bound_warnings[0], HasSubstr("may lie below it"));
  EXPECT_THAT(printed, HasSubstr("warning: kp = "));
  EXPECT_THAT(printed, HasSubstr("lower limit of its range [0.5, 5]"));
  const std::string best = ::armtwin::test::read_test_file(dir + "/out/best.toml");
  EXPECT_THAT(best, HasSubstr("# warning: kp = "));
  EXPECT_THAT(best, HasSubstr("lower limit of its range [0.5, 5]"));
  // trace.csv names the parameter's column with its unit; sensitivity.csv gives it per row.
  const std::string trace = ::armtwin::test::read_test_file(dir + "/out/trace.csv");
  EXPECT_EQ(trace.substr(0, trace.find('\n')),
            "index,phase,kp_rad_s,objective,total_rms_deg,heading_rms_deg,inclination_rms_deg,"
            "worst_deg");
  const std::string sens = ::armtwin::test::read_test_file(dir + "/out/sensitivity.csv");
  EXPECT_THAT(sens, HasSubstr("\nkp,rad/s,"));
  // The warning is a comment: the file still reads as a [fusion] table with the tuned kp.
  RunConfig rc;
  apply_fusion_file(dir + "/out/best.toml", rc);
  EXPECT_FLOAT_EQ(rc.system.node[0].firmware.fusion.mahony.kp,
                  static_cast<float>(rep.best_values[0]));
}

}  // namespace
}  // namespace armtwin::experiments::tuning
