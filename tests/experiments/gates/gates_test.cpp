// Gates files, their errors, the table and the exit codes of `armtwin gates`, on a short run.
#include "experiments/gates/gates.hpp"
#include "tests/support/test_files.hpp"
#include "tests/support/thrown.hpp"

#include "tests/experiments/gates/gates_cli.hpp"
#include "experiments/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

namespace armtwin::experiments::gates {
namespace {

using ::testing::HasSubstr;

std::string dir() {
  return ::armtwin::test::test_dir("gates_test").string();
}

std::string write(const std::string& name, const std::string& text) {
  return ::armtwin::test::write_test_file("gates_test", name, text);
}

// kRestShortScenario with `extra` appended (e.g. [[faults]]).
std::string short_scenario(const std::string& file = "rest.toml", const std::string& extra = "") {
  return write(file, std::string(::armtwin::test::kRestShortScenario) + extra);
}

// Runs `armtwin <args>` through the same registration the executable uses.
int run_cli(const std::vector<std::string>& args, std::string* out, std::string* err) {
  return ::armtwin::test::run_gates_cli(args, out, err);
}

TEST(GatesFile, GivenAnUnknownKeyWhenLoadedThenTheErrorNamesFileLineAndKey) {
  const std::string sc = short_scenario();
  const std::string p = write("bad_key.toml", test::gate(sc, "/nodes/forearm/after/total/rms_deg",
                                                         "threshold = 1.0\nthreshhold = 2.0\n"));
  const ScenarioError e = ::armtwin::test::config_error_of([&] { (void)load_gates(p); });
  EXPECT_EQ(e.file(), p);
  EXPECT_EQ(e.line(), 5);
  EXPECT_THAT(e.key(), HasSubstr("threshhold"));
}

TEST(GatesFile, GivenABadComparisonOrPointerWhenLoadedThenRefused) {
  const std::string sc = short_scenario();
  EXPECT_THROW(load_gates(write("bad_cmp.toml", test::gate(sc, "/wall_s",
                                                           "threshold = 1\n"
                                                           "comparison = \"=<\"\n"))),
               ScenarioError);
  EXPECT_THROW(
      load_gates(write("bad_ptr.toml", test::gate(sc, "nodes.forearm", "threshold = 1\n"))),
      ScenarioError);
  EXPECT_THROW(load_gates(write("no_sc.toml",
                                "[[gate]]\nscenario = \"nope.toml\"\n"
                                "metric = \"/wall_s\"\nthreshold = 1\n")),
               ScenarioError);
}

TEST(GatesCli, GivenAPassingAndAFailingGateWhenRunThenExit1AndTheTableShowsBothWithMargins) {
  const std::string sc = short_scenario();
  // The value itself, worked out by the runner directly.
  const double rms = test::forearm_total_rms_deg(sc);
  ASSERT_GT(rms, 0.0);  // noisy sensors: never exactly zero
  const std::string p =
      write("mixed.toml", test::passing_and_failing_gates(sc, rms, "\"half the error\""));
  std::string out, err;
  EXPECT_EQ(run_cli({"gates", p, "-q"}, &out, &err), 1);
  EXPECT_THAT(out, HasSubstr("PASS"));
  EXPECT_THAT(out, HasSubstr("FAIL"));
  EXPECT_THAT(out, HasSubstr("half the error"));
  EXPECT_THAT(out, HasSubstr("2 gates: 1 passed, 1 failed"));
  const auto results = run_gates(load_gates(p), GatesOptions{0, "", true});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_TRUE(results[0].passed);
  EXPECT_FALSE(results[1].passed);
  EXPECT_DOUBLE_EQ(results[0].value, rms);
  EXPECT_NEAR(results[0].margin, rms, 1e-6 * rms);       // 2 rms - rms
  EXPECT_NEAR(results[1].margin, -rms / 2, 1e-6 * rms);  // rms/2 - rms
}

TEST(GatesCli, GivenAScenarioWhoseForearmHasNoImuWhenGatedThenTheGateFailsWithTheRunsReason) {
  // GIVEN the short rest with the forearm's IMU absent: the forearm never gives an attitude, so
  // its error statistics are over no sample (0, which a "< threshold" gate would pass)
  const std::string sc = short_scenario("no_imu.toml", R"([[faults]]
node = "forearm"
chip = "icm20602"
kind = "absent"
)");
  const std::string p =
      write("no_imu_gates.toml",
            test::gate(sc, "/nodes/forearm/after/total/rms_deg", "threshold = 5.0\n"));
  // WHEN the gates run
  std::string out, err;
  EXPECT_EQ(run_cli({"gates", p, "-q"}, &out, &err), 1);
  // THEN the gate fails, naming the run's failure
  EXPECT_THAT(out, HasSubstr("FAIL"));
  EXPECT_THAT(out, HasSubstr("the run failed: the forearm node never produced an attitude"));
  const auto results = run_gates(load_gates(p), GatesOptions{0, "", true});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].passed);
}

TEST(GatesCli, GivenAMetricNotInMetricsJsonWhenRunThenExit2NamingFileLineAndKey) {
  const std::string sc = short_scenario();
  const std::string p =
      write("missing.toml", test::gate(sc, "/nodes/elbow/after/total/rms_deg", "threshold = 1\n"));
  std::string out, err;
  EXPECT_EQ(run_cli({"gates", p, "-q"}, &out, &err), 2);
  EXPECT_THAT(err, HasSubstr(p + ":3"));  // the metric's line
  EXPECT_THAT(err, HasSubstr("gate[0].metric"));
  EXPECT_EQ(run_cli({"gates", dir() + "/does_not_exist.toml", "-q"}, &out, &err), 2);
}

TEST(GatesCli, GivenAllGatesPassWhenRunThenExit0) {
  const std::string sc = short_scenario();
  const std::string p = write("pass.toml", test::gate(sc, "/scored_samples",
                                                      "comparison = \">=\"\n"
                                                      "threshold = 1000\n"));
  std::string out, err;
  EXPECT_EQ(run_cli({"gates", p, "-q"}, &out, &err), 0) << out << err;
  EXPECT_THAT(out, HasSubstr("1 gates: 1 passed, 0 failed"));
}

// Every numeric leaf of a JSON value as a pointer, e.g. /nodes/forearm/after/total/rms_deg.
void numeric_pointers(const nlohmann::json& j, const std::string& at,
                      std::vector<std::string>& out) {
  if (j.is_number()) out.push_back(at);
  if (j.is_object())
    for (const auto& [k, v] : j.items()) numeric_pointers(v, at + "/" + k, out);
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) numeric_pointers(j[i], at + "/" + std::to_string(i), out);
}

// GIVEN real runs of an arm and a rig scenario WHEN every number their metrics.json holds is
// checked against the schema the gates check before running THEN none is refused, and a
// misspelt key and a key of the other scene are.
TEST(MetricsSchema, GivenRealRunsWhenEveryMetricIsCheckedThenTheSchemaAcceptsAllAndOnlyThose) {
  const std::string rig = write("rig.toml", R"(
[scenario]
name = "rig_short"
seed = 4
[truth]
scene = "rig"
[motion]
kind = "rig_swing"
cycles = 1
lead_in = "1 s"
)");
  for (const std::string& path : {short_scenario(), rig}) {
    const Scenario s = load_scenario(path);
    const nlohmann::json metrics = run_scenario(s, load_run_config(s), RunOutputs{}).to_json();
    std::vector<std::string> pointers;
    numeric_pointers(metrics, "", pointers);
    ASSERT_GT(pointers.size(), 100u) << path;
    const nlohmann::json schema = metrics_schema(s);
    for (const auto& p : pointers) EXPECT_EQ(check_metric_pointer(schema, p), "") << path << p;
    EXPECT_NE(check_metric_pointer(schema, "/nodes/forearm/after/total/rms_dg"), "");
    const bool on_rig = s.truth.scene == sim::SceneKind::kRig;
    EXPECT_EQ(check_metric_pointer(schema, "/rig/moves/0/forearm/after/overshoot_deg").empty(),
              on_rig);
    EXPECT_EQ(check_metric_pointer(schema, "/joints/relative/elbow_flexion/rms_deg").empty(),
              !on_rig);
  }
}

}  // namespace
}  // namespace armtwin::experiments::gates
