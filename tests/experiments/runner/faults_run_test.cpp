// End to end: a short scenario per fault kind through truth, chips, both nodes' firmware and the
// runner. Each run must survive (finite errors, both nodes give attitudes unless the fault takes
// the IMU away at power-up), count the injection in metrics.json and show the firmware's flag.
#include "experiments/runner/faults_config.hpp"
#include "experiments/runner/runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace armtwin::experiments {
namespace {

// 3 s: boot and calibration at rest until 1.5 s, then the elbow flexes at 30 deg/s (so the
// forearm's readings change), the fault over [1.5 s, 2.5 s) unless the case says otherwise.
std::string scenario_text(const std::string& fault) {
  return R"([scenario]
name = "fault_case"
seed = 11
[truth]
scene = "arm"
[motion]
kind = "elbow_ramp"
rate = "30 deg/s"
from = "10 deg"
to = "50 deg"
hold_before = "1.5 s"
hold_after = "0.2 s"
[[faults]]
)" + fault;
}

struct FaultCase {
  std::string name;
  std::string fault;     // the [[faults]] entry's keys
  std::string key;       // metrics.json nodes.<node>.faults_injected key
  std::string bit_node;  // the node whose status must show `bit`
  std::string bit;       // a health bit name ("": none expected)
  bool fails = false;    // the run fails: a node without attitude
};

void PrintTo(const FaultCase& c, std::ostream* os) {
  *os << c.name;
}

const char* kWindow = "start = \"1.5 s\"\nstop = \"2.5 s\"\n";

std::vector<FaultCase> cases() {
  const std::string w = kWindow;
  auto f = [&](const std::string& node, const std::string& chip, const std::string& kind,
               const std::string& extra = "") {
    return "node = \"" + node + "\"\nchip = \"" + chip + "\"\nkind = \"" + kind + "\"\n" + extra;
  };
  return {
      {"ImuAbsentAtPowerUp", f("forearm", "icm20602", "absent"), "icm20602.absent", "forearm",
       "imu_absent", true},
      {"ImuWrongIdAtPowerUp", f("forearm", "icm20602", "wrong_id"), "icm20602.wrong_id", "forearm",
       "imu_wrong_id", true},
      {"ImuTransient", f("forearm", "icm20602", "transient", w + "rate = 0.05\n"),
       "icm20602.transient", "forearm", "imu_bus_error"},
      {"ImuStop", f("forearm", "icm20602", "stop", w), "icm20602.stop", "forearm", "imu_lost"},
      {"ImuStuck", f("forearm", "icm20602", "stuck", w), "icm20602.stuck", "forearm", "imu_stuck"},
      {"AccSaturated", f("forearm", "icm20602", "saturate_acc", w), "icm20602.saturate_acc",
       "forearm", "acc_saturated"},
      {"GyroSaturated", f("forearm", "icm20602", "saturate_gyro", w), "icm20602.saturate_gyro",
       "forearm", "gyro_saturated"},
      {"MagAbsentAtPowerUp", f("upper_arm", "ak8975", "absent"), "ak8975.absent", "upper_arm",
       "mag_absent"},
      {"MagWrongIdAtPowerUp", f("upper_arm", "ak8975", "wrong_id"), "ak8975.wrong_id", "upper_arm",
       "mag_wrong_id"},
      {"MagTransient", f("upper_arm", "ak8975", "transient", w + "rate = 0.1\n"),
       "ak8975.transient", "upper_arm", "mag_bus_error"},
      {"MagStop", f("upper_arm", "ak8975", "stop", w), "ak8975.stop", "upper_arm", "mag_bus_error"},
      {"MagStuck", f("forearm", "ak8975", "stuck", w), "ak8975.stuck", "forearm", "mag_stuck"},
      {"MagDerr", f("upper_arm", "ak8975", "derr", w + "rate = 0.5\n"), "ak8975.derr", "upper_arm",
       "mag_data_error"},
      {"MagHofl", f("upper_arm", "ak8975", "hofl", w + "rate = 0.5\n"), "ak8975.hofl", "upper_arm",
       "mag_overflow"},
      {"SlaveLinkDrop", f("forearm", "link", "drop", w + "rate = 0.01\n"), "link.drop", "upper_arm",
       "slave_link_crc"},
      {"SlaveLinkCorrupt", f("forearm", "link", "corrupt", w + "rate = 0.01\n"), "link.corrupt",
       "upper_arm", "slave_link_crc"},
      {"HostLinkDrop", f("upper_arm", "link", "drop", w + "rate = 0.01\n"), "link.drop", "", ""},
      {"HostLinkCorrupt", f("upper_arm", "link", "corrupt", w + "rate = 0.01\n"), "link.corrupt",
       "", ""},
      {"ForearmReset", f("forearm", "node", "reset", "start = \"1.6 s\"\n"), "node.reset",
       "forearm", "reset_seen"},
      // 1.6 s is on the move (30 deg/s until 2.8 s): the calibration after the boot is refused
      {"ForearmResetOnTheMove", f("forearm", "node", "reset", "start = \"1.6 s\"\n"),
       "node.reset", "forearm", "calibration_motion"},
      {"MasterReset", f("upper_arm", "node", "reset", "start = \"1.6 s\"\n"), "node.reset",
       "upper_arm", "reset_seen"},
  };
}

class FaultRun : public ::testing::TestWithParam<FaultCase> {};

bool contains(const nlohmann::json& names, const std::string& n) {
  return std::find(names.begin(), names.end(), n) != names.end();
}

// GIVEN a 3 s scenario with one fault WHEN it runs THEN the run survives: every error statistic
// is finite and both nodes gave attitudes (or, for an IMU absent or of the wrong kind at
// power-up, the run fails naming that node); metrics.json counts the fault's injections and the
// node's status shows the firmware's flag for it.
TEST_P(FaultRun, GivenOneFaultWhenRunThenItSurvivesCountsTheFaultAndFlagsIt) {
  const FaultCase& c = GetParam();
  const Scenario sc = parse_scenario(scenario_text(c.fault), "fault_case.toml");
  const RunResult r = run_scenario(sc, load_run_config(sc), RunOutputs{});
  const nlohmann::json j = r.to_json();
  for (const char* n : {"upper_arm", "forearm"}) {
    for (const char* m : {"before", "after"})
      for (const char* a : {"roll", "pitch", "yaw", "total"})
        for (const char* s : {"mean_deg", "rms_deg", "max_deg"})
          EXPECT_TRUE(std::isfinite(j["nodes"][n][m][a][s].get<double>())) << n << m << a << s;
  }
  const std::string node = c.fault.substr(8, c.fault.find('"', 8) - 8);
  EXPECT_GT(j["nodes"][node]["faults_injected"][c.key].get<uint64_t>(), 0u) << j["nodes"][node];
  if (!c.bit.empty()) {
    EXPECT_TRUE(contains(j["nodes"][c.bit_node]["health"]["status_seen"], c.bit))
        << c.bit << " not in " << j["nodes"][c.bit_node]["health"]["status_seen"];
  }
  if (c.fails) {
    ASSERT_EQ(r.faults.failures.size(), 1u);
    EXPECT_NE(r.faults.failures[0].find("forearm node never produced an attitude"),
              std::string::npos)
        << r.faults.failures[0];
    EXPECT_EQ(j["nodes"]["forearm"]["health"]["attitude_samples"], 0);
  } else {
    EXPECT_TRUE(r.faults.failures.empty()) << r.faults.failures[0];
    EXPECT_GT(r.scored_samples, 0);
    for (const char* n : {"upper_arm", "forearm"})
      EXPECT_GT(j["nodes"][n]["health"]["attitude_samples"].get<int64_t>(), 0) << n;
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, FaultRun, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

// GIVEN a lossy link from the master to the host WHEN the scenario runs THEN the host's decoder
// counts what the master cannot know: lost frames (drop) or CRC errors (corrupt), equal to the
// link counters metrics.json has always carried.
TEST(FaultRunHostLink, GivenHostLinkFaultsWhenRunThenTheHostDecoderCountsThem) {
  for (const char* kind : {"drop", "corrupt"}) {
    SCOPED_TRACE(kind);
    const Scenario sc = parse_scenario(
        scenario_text(std::string("node = \"upper_arm\"\nchip = \"link\"\nkind = \"") + kind +
                      "\"\n" + kWindow + "rate = 0.01\n"),
        "fault_case.toml");
    const RunResult r = run_scenario(sc, load_run_config(sc), RunOutputs{});
    const nlohmann::json j = r.to_json();
    const auto& host = j["link"]["host"];
    if (std::string(kind) == "corrupt") {
      EXPECT_GT(host["crc_errors"].get<uint64_t>(), 0u);
      EXPECT_EQ(host["crc_errors"], j["link"]["host_crc_errors"]);
    }
    EXPECT_GT(host["lost"].get<uint64_t>(), 0u);  // a damaged frame is lost to the host too
    EXPECT_EQ(host["lost"], j["link"]["host_frames_lost"]);
  }
}

// GIVEN the shipped experiments/scenarios/faults_mix.toml WHEN it runs twice THEN it survives
// (no failure, finite errors), every fault it configures acted at least once, and the two
// metrics.json agree byte for byte (but for the wall time).
TEST(FaultRunMix, GivenTheShippedMixWhenRunTwiceThenEveryFaultActsAndTheMetricsAreIdentical) {
  const Scenario sc = load_scenario("experiments/scenarios/faults_mix.toml");
  const RunConfig rc = load_run_config(sc);
  auto once = [&] {
    nlohmann::json j = run_scenario(sc, rc, RunOutputs{}).to_json();
    j.erase("wall_s");
    return j;
  };
  const nlohmann::json a = once();
  EXPECT_TRUE(a["failures"].empty()) << a["failures"];
  int kinds = 0;
  for (const char* n : {"upper_arm", "forearm"}) {
    EXPECT_TRUE(std::isfinite(a["nodes"][n]["after"]["total"]["rms_deg"].get<double>()));
    for (const auto& [k, v] : a["nodes"][n]["faults_injected"].items()) {
      EXPECT_GT(v.get<uint64_t>(), 0u) << n << " " << k;
      ++kinds;
    }
  }
  EXPECT_EQ(kinds, 9);
  EXPECT_EQ(once().dump(), a.dump());
}

}  // namespace
}  // namespace armtwin::experiments
