// The [clocks] table of a scenario: node oscillators, the sync rate, the joint-angle pairing.
#include "experiments/runner/run_config.hpp"
#include "experiments/runner/runner.hpp"
#include "tests/experiments/runner/runner_test_util.hpp"

#include <gtest/gtest.h>

#include <string>

namespace armtwin::experiments {
namespace {

Scenario rest_scenario(const std::string& extra, double seconds = 2.0) {
  return testing::resting_arm("clocks_test", 3, seconds, extra);
}

// The error message of loading `extra`, or "" when it loads.
std::string load_error(const std::string& extra) {
  try {
    (void)load_run_config(rest_scenario(extra));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfigClocks, GivenNoClocksTableWhenLoadedThenBothClocksAreIdealAndSyncIs1Hz) {
  const RunConfig rc = load_run_config(rest_scenario(""));
  for (const auto& n : rc.system.node) EXPECT_TRUE(n.clock.ideal());
  EXPECT_EQ(rc.system.slave.sync_every_ticks, 1000u);
  EXPECT_EQ(rc.system.master.pairing, firmware::node::JointPairing::kSameInstant);
}

TEST(RunConfigClocks, GivenEveryKeyWhenLoadedThenEachLandsInItsNodesParameters) {
  const RunConfig rc = load_run_config(rest_scenario(R"(
[clocks]
master_ppm = -12.5
slave_ppm = 30
master_ppm_std = 20
slave_ppm_std = 10
slave_drift_ppm_per_s = 0.01
master_random_walk_ppm_per_sqrt_s = 0.2
slave_offset = "3 ms"
sync_rate = "0.1 Hz"
pairing = "same_instant"
)"));
  const auto& m = rc.system.node[0].clock;
  const auto& s = rc.system.node[1].clock;
  EXPECT_EQ(m.frequency_error_ppm, -12.5);
  EXPECT_EQ(s.frequency_error_ppm, 30.0);
  EXPECT_EQ(m.frequency_error_std_ppm, 20.0);
  EXPECT_EQ(s.frequency_error_std_ppm, 10.0);
  EXPECT_EQ(s.drift_ppm_per_s, 0.01);
  EXPECT_EQ(m.drift_ppm_per_s, 0.0);
  EXPECT_EQ(m.random_walk_ppm_per_sqrt_s, 0.2);
  EXPECT_EQ(s.offset_ns, 3000000);
  EXPECT_EQ(m.offset_ns, 0);
  EXPECT_EQ(rc.system.slave.sync_every_ticks, 10000u);
  EXPECT_EQ(rc.system.master.pairing, firmware::node::JointPairing::kSameInstant);
  EXPECT_EQ(load_run_config(rest_scenario("[clocks]\nsync_rate = \"off\"\n"))
                .system.slave.sync_every_ticks,
            0u);
  EXPECT_EQ(load_run_config(rest_scenario("[clocks]\nsync_rate = \"10 Hz\"\n"))
                .system.slave.sync_every_ticks,
            100u);
}

TEST(RunConfigClocks, GivenBadValuesWhenLoadedThenTheErrorNamesFileLineAndKey) {
  const std::string rate = load_error("[clocks]\nsync_rate = \"3 Hz\"\n");
  EXPECT_NE(rate.find("clocks_test.toml:"), std::string::npos) << rate;
  EXPECT_NE(rate.find("clocks.sync_rate"), std::string::npos) << rate;
  EXPECT_NE(load_error("[clocks]\nsync_rate = \"1 s\"\n").find("clocks.sync_rate"),
            std::string::npos);
  EXPECT_NE(load_error("[clocks]\nslave_ppm_std = -1\n").find("clocks.slave_ppm_std"),
            std::string::npos);
  EXPECT_NE(load_error("[clocks]\nmaster_ppm = \"20 ppm\"\n").find("clocks.master_ppm"),
            std::string::npos);
  EXPECT_NE(load_error("[clocks]\npairing = \"nearest\"\n").find("clocks.pairing"),
            std::string::npos);
  EXPECT_NE(load_error("[clocks]\nslave_pm = 3\n").find("clocks.slave_pm"), std::string::npos);
}

TEST(RunConfigClocks, GivenASlave50PpmFastWhenRunThenMetricsHoldItsPpmAndTheSkewWithinBounds) {
  // GIVEN a 5 s run: syncs at about 1.1, 2.1, 3.1, 4.1 s
  const Scenario sc = rest_scenario("[clocks]\nslave_ppm = 50\n", 5.0);
  const RunResult r = run_scenario(sc, load_run_config(sc), RunOutputs{});
  const auto j = r.to_json();
  EXPECT_EQ(j["clocks"]["slave_ppm"], 50.0);
  EXPECT_EQ(j["clocks"]["master_ppm"], 0.0);
  EXPECT_EQ(j["clocks"]["sync_rate_hz"], 1.0);
  EXPECT_GT(r.clock_skew_us.count(), 3000);
  // THEN within one sync's error (503 us, firmware/ports/host tests) plus the rate error of two
  // pairs one second apart over the 1 s to the next sync (1005 us): scored from the first tick
  EXPECT_LE(r.clock_skew_us.max_abs(), 503.0 + 1005.0 * 1.002);
  EXPECT_EQ(j["clocks"]["skew_max_us"], r.clock_skew_us.max_abs());
}

}  // namespace
}  // namespace armtwin::experiments
