// Errors in the tables the run reads after the truth ([sensors] and its chip sub-tables, [fusion],
// [scoring], [[faults]]) name the scenario file, the line the key is on and the dotted key.
#include "experiments/runner/run_config.hpp"
#include "tests/experiments/runner/runner_test_util.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <string>

namespace armtwin::experiments {
namespace {

// Eight lines of a valid scenario; `extra` starts on line 9.
Scenario scenario_with(const std::string& extra) {
  return testing::resting_arm("positions_test", 3, 2.0, extra);
}

// The error of loading the run's configuration for `extra` (fails the test if there is none).
ScenarioError error_of(const std::string& extra) {
  return ::armtwin::test::config_error_of([&] { (void)load_run_config(scenario_with(extra)); },
                                          extra);
}

// GIVEN a misspelt key in a node's gyro table, three tables deep in [sensors], on line 11
// WHEN the run's configuration is loaded
// THEN the error names the scenario file, line 11 column 1 and the key's full dotted name.
TEST(RunConfigPositions, GivenATypoInASensorsSubTableWhenLoadedThenTheErrorNamesItsLine) {
  const ScenarioError e = error_of(
      "[sensors.forearm.icm20602.gyro]\n"        // line 9
      "noise_density = \"0.004 dps/sqrtHz\"\n"   // line 10
      "noise_densty = \"0.004 dps/sqrtHz\"\n");  // line 11
  EXPECT_EQ(e.file(), std::string(ARMTWIN_SOURCE_DIR) + "/positions_test.toml");
  EXPECT_EQ(e.line(), 11) << e.what();
  EXPECT_EQ(e.column(), 1) << e.what();  // the key, at the start of its line
  EXPECT_EQ(e.key(), "sensors.forearm.icm20602.gyro.noise_densty") << e.what();
}

// GIVEN a rate where the AK8975's noise (a field) is expected, on line 10
// WHEN loaded THEN the unit error names line 10 and the key.
TEST(RunConfigPositions, GivenAWrongUnitInTheMagnetometerTableWhenLoadedThenTheErrorNamesItsLine) {
  const ScenarioError e = error_of("[sensors.ak8975]\nnoise = \"0.3 deg/s\"\n");
  EXPECT_EQ(e.line(), 10) << e.what();
  EXPECT_EQ(e.key(), "sensors.ak8975.noise") << e.what();
  EXPECT_NE(std::string(e.what()).find("\"deg/s\""), std::string::npos) << e.what();
}

// GIVEN a misspelt key in [fusion] (line 11) and in [scoring] (line 10)
// WHEN loaded THEN each error names its own line and key, not 0:0.
TEST(RunConfigPositions, GivenTyposInFusionAndScoringWhenLoadedThenTheErrorsNameTheirLines) {
  const ScenarioError fusion = error_of("[fusion]\nkp = 1.0\nkii = 0.1\n");
  EXPECT_EQ(fusion.line(), 11) << fusion.what();
  EXPECT_EQ(fusion.key(), "fusion.kii") << fusion.what();
  const ScenarioError scoring = error_of("[scoring]\nsettle_bnd = \"2 deg\"\n");
  EXPECT_EQ(scoring.line(), 10) << scoring.what();
  EXPECT_EQ(scoring.key(), "scoring.settle_bnd") << scoring.what();
}

// GIVEN a faults array, at the top of the file, whose second entry (line 4) is not a table
// WHEN loaded THEN the error names line 4 and the entry.
TEST(RunConfigPositions, GivenAFaultsEntryThatIsNoTableWhenLoadedThenTheErrorNamesItsLine) {
  const std::string text =
      "faults = [\n"  // line 1
      "  { chip = \"icm20602\", kind = \"stuck\", node = \"forearm\", start = \"1 s\" },\n"
      "  # a comment\n"
      "  3,\n"  // line 4
      "]\n"
      "[scenario]\nname = \"positions_test\"\n[truth]\nscene = \"arm\"\n"
      "[motion]\nkind = \"rest\"\nduration = \"2 s\"\n";
  const Scenario sc = parse_scenario(text, "faults_test.toml");
  try {
    (void)load_run_config(sc);
    ADD_FAILURE() << "no ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_EQ(e.key(), "faults[1]") << e.what();
  }
}

}  // namespace
}  // namespace armtwin::experiments
