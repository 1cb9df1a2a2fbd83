// The scenario's [[faults]] entries: what they set on the nodes, and every bad value refused with
// its file, line and key.
#include "experiments/runner/faults_config.hpp"
#include "experiments/runner/run_config.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <string>

namespace armtwin::experiments {
namespace {

constexpr int64_t kMs = 1'000'000;

// Lines 1..8 are the scenario; the first [[faults]] table starts on line 9.
std::string with_faults(const std::string& faults) {
  return "[scenario]\nname = \"f\"\nseed = 4\n[truth]\nscene = \"arm\"\n[motion]\nkind = "
         "\"rest\"\nduration = \"10 s\"\n" +
         faults;
}

RunConfig config_of(const std::string& faults) {
  return load_run_config(parse_scenario(with_faults(faults), "faults.toml"));
}

// GIVEN one entry of each target WHEN read THEN the chip faults, the link fault and the reset
// land on their node with their windows in ns, rates and id; the other node gets none.
TEST(FaultsConfig, GivenEntriesWhenReadThenEachLandsOnItsNodeAndChip) {
  const RunConfig rc = config_of(R"([[faults]]
node = "forearm"
chip = "icm20602"
kind = "transient"
start = "5 s"
stop = "8 s"
rate = 0.01
[[faults]]
node = "forearm"
chip = "ak8975"
kind = "wrong_id"
id = 0x47
[[faults]]
node = "upper_arm"
chip = "link"
kind = "corrupt"
start = "250 ms"
rate = 0.5
[[faults]]
node = "upper_arm"
chip = "node"
kind = "reset"
start = "7.5 s"
)");
  const auto& fa = rc.system.node[1];
  const auto& ua = rc.system.node[0];
  ASSERT_EQ(fa.imu_faults.size(), 1u);
  EXPECT_EQ(fa.imu_faults[0].kind, sim::bus::ChipFaultKind::kTransient);
  EXPECT_EQ(fa.imu_faults[0].start_ns, 5000 * kMs);
  EXPECT_EQ(fa.imu_faults[0].stop_ns, 8000 * kMs);
  EXPECT_DOUBLE_EQ(fa.imu_faults[0].rate, 0.01);
  ASSERT_EQ(fa.mag_faults.size(), 1u);
  EXPECT_EQ(fa.mag_faults[0].kind, sim::bus::ChipFaultKind::kWrongId);
  EXPECT_EQ(fa.mag_faults[0].id, 0x47);
  EXPECT_EQ(fa.mag_faults[0].start_ns, 0);
  EXPECT_EQ(fa.mag_faults[0].stop_ns, sim::bus::kForever);
  ASSERT_EQ(ua.link_faults.size(), 1u);
  EXPECT_EQ(ua.link_faults[0].kind, firmware::host::LinkFault::Kind::kCorrupt);
  EXPECT_EQ(ua.link_faults[0].start_ns, 250 * kMs);
  EXPECT_DOUBLE_EQ(ua.link_faults[0].rate, 0.5);
  ASSERT_EQ(ua.reset_at_ns.size(), 1u);
  EXPECT_EQ(ua.reset_at_ns[0], 7500 * kMs);
  EXPECT_TRUE(ua.imu_faults.empty() && ua.mag_faults.empty() && fa.link_faults.empty() &&
              fa.reset_at_ns.empty());
}

struct BadFault {
  const char* name;
  std::string faults;
  int line;
  std::string key;
  std::string words;
};
void PrintTo(const BadFault& c, std::ostream* os) {
  *os << c.name;
}

class FaultsConfigBad : public ::testing::TestWithParam<BadFault> {};

// GIVEN a bad [[faults]] entry WHEN the run configuration is read THEN a ScenarioError names the
// file, the line of the bad key, the key and why.
TEST_P(FaultsConfigBad, GivenABadEntryWhenReadThenTheErrorNamesFileLineAndKey) {
  const BadFault& c = GetParam();
  const ScenarioError e = ::armtwin::test::config_error_of([&] { (void)config_of(c.faults); });
  const std::string what = e.what();
  EXPECT_EQ(e.file(), "faults.toml");
  EXPECT_EQ(e.line(), c.line) << what;
  EXPECT_NE(what.find("'" + c.key + "'"), std::string::npos) << what;
  EXPECT_NE(what.find(c.words), std::string::npos) << what;
}

const std::string kHead = "[[faults]]\nnode = \"forearm\"\n";  // lines 9, 10

INSTANTIATE_TEST_SUITE_P(
    Cases, FaultsConfigBad,
    ::testing::Values(
        BadFault{"UnknownNode",
                 "[[faults]]\nnode = \"hand\"\nchip = \"icm20602\"\nkind = \"stuck\"\n", 10,
                 "faults[0].node", "\"hand\" is not one of"},
        BadFault{"KindOfAnotherChip", kHead + "chip = \"icm20602\"\nkind = \"derr\"\n", 12,
                 "faults[0].kind", "\"derr\" is not one of"},
        BadFault{"LinkKindOnAChip", kHead + "chip = \"ak8975\"\nkind = \"drop\"\n", 12,
                 "faults[0].kind", "is not one of"},
        BadFault{"RateAboveOne", kHead + "chip = \"link\"\nkind = \"drop\"\nrate = 1.5\n", 13,
                 "faults[0].rate", "(0, 1]"},
        BadFault{"RateZero", kHead + "chip = \"ak8975\"\nkind = \"transient\"\nrate = 0\n", 13,
                 "faults[0].rate", "(0, 1]"},
        BadFault{"RateNan", kHead + "chip = \"ak8975\"\nkind = \"hofl\"\nrate = nan\n", 13,
                 "faults[0].rate", "finite"},
        BadFault{"RateOnAKindWithout",
                 kHead + "chip = \"icm20602\"\nkind = \"stuck\"\nrate = 0.5\n", 13,
                 "faults[0].rate", "only transient"},
        BadFault{"StopBeforeStart",
                 kHead + "chip = \"icm20602\"\nkind = \"stuck\"\nstart = \"5 s\"\nstop = \"4 s\"\n",
                 14, "faults[0].stop", "must come after start"},
        BadFault{"StartAfterTheRun",
                 kHead + "chip = \"icm20602\"\nkind = \"stop\"\nstart = \"12 s\"\n", 13,
                 "faults[0].start", "never act"},
        BadFault{"NegativeStart",
                 kHead + "chip = \"icm20602\"\nkind = \"stop\"\nstart = \"-1 s\"\n", 13,
                 "faults[0].start", "not negative"},
        BadFault{"StartWithoutUnit", kHead + "chip = \"icm20602\"\nkind = \"stop\"\nstart = 5\n",
                 13, "faults[0].start", "unit"},
        BadFault{"StopOnAReset",
                 kHead + "chip = \"node\"\nkind = \"reset\"\nstart = \"1 s\"\nstop = \"2 s\"\n", 14,
                 "faults[0].stop", "no stop"},
        BadFault{"TheExpectedId", kHead + "chip = \"icm20602\"\nkind = \"wrong_id\"\nid = 0x12\n",
                 13, "faults[0].id", "the identity the firmware expects"},
        BadFault{"IdBeyondAByte", kHead + "chip = \"ak8975\"\nkind = \"wrong_id\"\nid = 256\n", 13,
                 "faults[0].id", "0..255"},
        BadFault{"IdOnAnotherKind", kHead + "chip = \"ak8975\"\nkind = \"stuck\"\nid = 3\n", 13,
                 "faults[0].id", "only wrong_id"},
        BadFault{"UnknownKey", kHead + "chip = \"ak8975\"\nkind = \"stuck\"\nwhen = \"1 s\"\n", 13,
                 "faults[0].when", "unknown key"},
        BadFault{"MissingKind", kHead + "chip = \"ak8975\"\n", 9, "faults[0]",
                 "missing required key"},
        BadFault{"SecondEntryNamed",
                 kHead + "chip = \"ak8975\"\nkind = \"stuck\"\n" + kHead +
                     "chip = \"ak8975\"\nkind = \"stuck\"\nstart = \"20 s\"\n",
                 17, "faults[1].start", "never act"}),
    [](const auto& info) { return std::string(info.param.name); });

// GIVEN `faults = 3` at the top of the file WHEN read THEN the error names line 1 and asks for
// [[faults]] tables.
TEST(FaultsConfig, GivenFaultsThatAreNotTablesWhenReadThenTheErrorAsksForThem) {
  const ScenarioError e = ::armtwin::test::config_error_of([&] {
    (void)load_run_config(parse_scenario("faults = 3\n" + with_faults(""), "faults.toml"));
  });
  EXPECT_EQ(e.line(), 1);
  EXPECT_NE(std::string(e.what()).find("key 'faults': expected [[faults]] tables"),
            std::string::npos)
      << e.what();
}

// GIVEN a [[faults]] entry WHEN the scenario alone is loaded (armtwin check) THEN it is accepted
// there: the runner's loader checks it.
TEST(FaultsConfig, GivenFaultsWhenTheScenarioIsLoadedThenTheKeyIsAccepted) {
  EXPECT_NO_THROW(parse_scenario(
      with_faults("[[faults]]\nnode = \"forearm\"\nchip = \"node\"\nkind = \"reset\"\n"),
      "faults.toml"));
}

}  // namespace
}  // namespace armtwin::experiments
