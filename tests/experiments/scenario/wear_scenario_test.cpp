// Tests of the [wear] table of a scenario file: every key read with its unit into
// sim::world::WearParams, and each bad value an error naming file, line and key.
#include "experiments/scenario/scenario.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace armtwin::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Lines 1-11: a minimal scenario resting 3 s; [wear] starts on line 12.
const char* kHead = R"([scenario]
name = "w"

[truth]
scene = "arm"

[motion]
kind = "elbow_ramp"
rate = "10 deg/s"
to = "20 deg"
hold_before = "3 s"
)";

Scenario parse(const std::string& wear) {
  return parse_scenario(std::string(kHead) + wear, "w.toml");
}

ScenarioError error_of(const std::string& wear) {
  return ::armtwin::test::config_error_of([&] { parse(wear); }, wear);
}

// GIVEN no [wear] WHEN parsed THEN the nodes are not worn (today's in-place behaviour).
TEST(ScenarioWear, GivenNoWearTableWhenParsedThenNotWorn) {
  EXPECT_FALSE(parse("").wear.has_value());
}

// GIVEN every key with its unit WHEN parsed THEN the params hold the SI values.
TEST(ScenarioWear, GivenEveryKeyWhenParsedThenParamsInSi) {
  const Scenario sc = parse(R"([wear]
misalignment_std = "3 deg"
tissue = true
tissue_frequency = "12 Hz"
tissue_damping = 0.4
tissue_rotation = false
slip_rate = "0.5 deg/s"
calibration = "table"
table_time = "1.4 s"
don_time = "800 ms"
nodes = ["forearm"]

[[wear.slip]]
at = "2.5 s"
angle = "4 deg"
duration = "300 ms"
)");
  ASSERT_TRUE(sc.wear.has_value());
  const auto& w = *sc.wear;
  EXPECT_NEAR(w.misalignment_std_rad, 3 * kDeg, 1e-15);
  EXPECT_TRUE(w.tissue.enabled);
  EXPECT_DOUBLE_EQ(w.tissue.frequency_hz, 12.0);
  EXPECT_DOUBLE_EQ(w.tissue.damping_ratio, 0.4);
  EXPECT_FALSE(w.tissue.rotation);
  EXPECT_TRUE(w.tissue.translation);
  EXPECT_NEAR(w.slip_rate_rad_s, 0.5 * kDeg, 1e-15);
  EXPECT_EQ(w.calibration, sim::world::CalibrationPose::kTable);
  EXPECT_DOUBLE_EQ(w.table_time_s, 1.4);
  EXPECT_DOUBLE_EQ(w.don_time_s, 0.8);
  EXPECT_FALSE(w.nodes[0]);
  EXPECT_TRUE(w.nodes[1]);
  ASSERT_EQ(w.slips.size(), 1u);
  EXPECT_DOUBLE_EQ(w.slips[0].t_s, 2.5);
  EXPECT_NEAR(w.slips[0].angle_rad, 4 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(w.slips[0].duration_s, 0.3);
}

// GIVEN a bad value WHEN parsed THEN the error names the file, the line and the key.
TEST(ScenarioWear, GivenBadValuesWhenParsedThenErrorNamesFileLineAndKey) {
  struct Case {
    const char* text;
    int line;
    const char* key;
  };
  const Case cases[] = {
      {"[wear]\nmisalignment_std = \"-1 deg\"\n", 13, "wear.misalignment_std"},
      {"[wear]\nmisalignment_std = \"2\"\n", 13, "wear.misalignment_std"},
      {"[wear]\ntissue_frequency = \"nan Hz\"\n", 13, "wear.tissue_frequency"},
      {"[wear]\ntissue_damping = -0.1\n", 13, "wear.tissue_damping"},
      {"[wear]\ncalibration = \"lap\"\n", 13, "wear.calibration"},
      {"[wear]\ndon_time = \"0 s\"\n", 13, "wear.don_time"},
      {"[wear]\ntissue_stiffness = \"1 N/m\"\n", 13, "wear.tissue_stiffness"},
      {"[wear]\n\n[[wear.slip]]\nat = \"1 s\"\nangle = \"2 deg\"\nduration = \"-1 s\"\n", 17,
       "wear.slip[0].duration"},
      // The motion rests 3 s: 2.5 s on the table and 1 s of donning do not fit.
      {"[wear]\ntable_time = \"2.5 s\"\ndon_time = \"1 s\"\n", 14, "wear.don_time"},
  };
  for (const Case& c : cases) {
    const ScenarioError e = error_of(c.text);
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("w.toml:" + std::to_string(c.line) + ":", 0), 0u) << c.text << what;
    EXPECT_NE(what.find(std::string("'") + c.key + "'"), std::string::npos) << c.text << what;
  }
  // The rest check explains itself.
  const std::string what = error_of("[wear]\ntable_time = \"2.5 s\"\n").what();
  EXPECT_NE(what.find("motion.hold_before"), std::string::npos) << what;
}

// GIVEN in-place calibration WHEN the motion does not rest THEN no rest is required.
TEST(ScenarioWear, GivenInPlaceWhenParsedThenNoRestRequired) {
  const Scenario sc = parse("[wear]\ncalibration = \"in_place\"\ntable_time = \"9 s\"\n");
  EXPECT_EQ(sc.wear->calibration, sim::world::CalibrationPose::kInPlace);
}

}  // namespace
}  // namespace armtwin::experiments
