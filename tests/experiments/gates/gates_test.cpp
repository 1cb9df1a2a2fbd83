// Gates files, their errors, the table and the exit codes of `armtwin gates`, on a short run.
#include "experiments/gates/gates.hpp"
#include "tests/support/test_files.hpp"

#include "experiments/cli/tune_command.hpp"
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

// 2.6 s at rest; scored after the level start.
std::string short_scenario() {
  return write("rest.toml", R"(
[scenario]
name = "rest_short"
seed = 3
[truth]
scene = "arm"
[motion]
kind = "rest"
duration = "2.6 s"
[scoring]
window = ["1.3 s", "10 s"]
)");
}

// Runs `armtwin <args>` through the same registration the executable uses.
int run_cli(const std::vector<std::string>& args, std::string* out, std::string* err) {
  CLI::App app("armtwin");
  std::map<const CLI::App*, std::function<int()>> actions;
  cli::register_tune_commands(
      app, [&](CLI::App* sub, std::function<int()> f) { actions[sub] = std::move(f); });
  std::vector<std::string> argv_s = {"armtwin"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<const char*> argv;
  for (const auto& a : argv_s) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  int rc = -1;
  for (auto* sub : app.get_subcommands()) rc = actions.at(sub)();
  *out = ::testing::internal::GetCapturedStdout();
  *err = ::testing::internal::GetCapturedStderr();
  return rc;
}

TEST(GatesFile, GivenAnUnknownKeyWhenLoadedThenTheErrorNamesFileLineAndKey) {
  const std::string sc = short_scenario();
  const std::string p =
      write("bad_key.toml", "[[gate]]\nscenario = \"" + sc +
                                "\"\nmetric = \"/nodes/forearm/after/total/rms_deg\"\n"
                                "threshold = 1.0\nthreshhold = 2.0\n");
  try {
    (void)load_gates(p);
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), p);
    EXPECT_EQ(e.line(), 5);
    EXPECT_THAT(e.key(), HasSubstr("threshhold"));
  }
}

TEST(GatesFile, GivenABadComparisonOrPointerWhenLoadedThenRefused) {
  const std::string sc = short_scenario();
  EXPECT_THROW(load_gates(write("bad_cmp.toml", "[[gate]]\nscenario = \"" + sc +
                                                    "\"\nmetric = \"/wall_s\"\nthreshold = 1\n"
                                                    "comparison = \"=<\"\n")),
               ScenarioError);
  EXPECT_THROW(
      load_gates(write("bad_ptr.toml", "[[gate]]\nscenario = \"" + sc +
                                           "\"\nmetric = \"nodes.forearm\"\nthreshold = 1\n")),
      ScenarioError);
  EXPECT_THROW(load_gates(write("no_sc.toml",
                                "[[gate]]\nscenario = \"nope.toml\"\n"
                                "metric = \"/wall_s\"\nthreshold = 1\n")),
               ScenarioError);
}

TEST(GatesCli, GivenAPassingAndAFailingGateWhenRunThenExit1AndTheTableShowsBothWithMargins) {
  const std::string sc = short_scenario();
  // The value itself, worked out by the runner directly.
  const Scenario s = load_scenario(sc);
  const double rms = run_scenario(s, load_run_config(s), RunOutputs{})
                         .to_json()["nodes"]["forearm"]["after"]["total"]["rms_deg"];
  ASSERT_GT(rms, 0.0);  // noisy sensors: never exactly zero
  const std::string p =
      write("mixed.toml", "[[gate]]\nscenario = \"" + sc +
                              "\"\nmetric = \"/nodes/forearm/after/total/rms_deg\"\nthreshold = " +
                              std::to_string(rms * 2) + "\n\n[[gate]]\nscenario = \"" + sc +
                              "\"\nmetric = \"/nodes/forearm/after/total/rms_deg\"\nthreshold = " +
                              std::to_string(rms / 2) + "\nwhy = \"half the error\"\n");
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

TEST(GatesCli, GivenAMetricNotInMetricsJsonWhenRunThenExit2NamingFileLineAndKey) {
  const std::string sc = short_scenario();
  const std::string p =
      write("missing.toml", "[[gate]]\nscenario = \"" + sc +
                                "\"\nmetric = \"/nodes/elbow/after/total/rms_deg\"\n"
                                "threshold = 1\n");
  std::string out, err;
  EXPECT_EQ(run_cli({"gates", p, "-q"}, &out, &err), 2);
  EXPECT_THAT(err, HasSubstr(p + ":1"));
  EXPECT_THAT(err, HasSubstr("gate[0].metric"));
  EXPECT_EQ(run_cli({"gates", dir() + "/does_not_exist.toml", "-q"}, &out, &err), 2);
}

TEST(GatesCli, GivenAllGatesPassWhenRunThenExit0) {
  const std::string sc = short_scenario();
  const std::string p =
      write("pass.toml", "[[gate]]\nscenario = \"" + sc +
                             "\"\nmetric = \"/scored_samples\"\ncomparison = \">=\"\n"
                             "threshold = 1000\n");
  std::string out, err;
  EXPECT_EQ(run_cli({"gates", p, "-q"}, &out, &err), 0) << out << err;
  EXPECT_THAT(out, HasSubstr("1 gates: 1 passed, 0 failed"));
}

}  // namespace
}  // namespace armtwin::experiments::gates
