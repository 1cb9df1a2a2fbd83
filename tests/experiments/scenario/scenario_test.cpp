#include "experiments/scenario/scenario.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <numbers>

namespace armtwin::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using ::armtwin::test::config_error_of;

const char* kHold = R"(# line 1
[scenario]
name = "hold"
seed = 7

[truth]
scene = "arm"
urdf = "models/arm.urdf"

[motion]
kind = "hold"
duration = "2 s"

[motion.joints]
shoulder_flexion = "30 deg"
elbow_flexion = "90 deg"
)";

TEST(Scenario, GivenValidHoldWhenParsedThenTruthConfigInSi) {
  const Scenario sc = parse_scenario(kHold, "hold.toml");
  EXPECT_EQ(sc.name, "hold");
  EXPECT_EQ(sc.seed, 7u);
  EXPECT_EQ(sc.truth.scene, sim::SceneKind::kArm);
  const auto& hold = std::get<sim::Hold>(sc.truth.motion);
  EXPECT_DOUBLE_EQ(hold.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(hold.q_rad.at("shoulder_flexion"), 30 * kDeg);
  EXPECT_DOUBLE_EQ(hold.q_rad.at("elbow_flexion"), 90 * kDeg);
}

TEST(Scenario, GivenElbowBeyond140WhenParsedThenErrorNamesKeyLineAndRange) {
  std::string text = kHold;
  text.replace(text.find("\"90 deg\""), 8, "\"150 deg\"");
  const auto e = config_error_of([&] { parse_scenario(text, "s.toml"); });
  EXPECT_EQ(e.line(), 16);
  EXPECT_EQ(e.key(), "motion.joints.elbow_flexion");
  EXPECT_NE(std::string(e.what()).find("150 deg is outside"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("140 deg"), std::string::npos) << e.what();
}

TEST(Scenario, GivenWrongUnitWhenParsedThenErrorAtThatKey) {
  std::string text = kHold;
  text.replace(text.find("\"2 s\""), 5, "\"2 deg\"");
  const auto e = config_error_of([&] { parse_scenario(text, "s.toml"); });
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.key(), "motion.duration");
}

TEST(Scenario, GivenUnknownKeyWhenParsedThenErrorNamesIt) {
  std::string text = kHold;
  text.replace(text.find("scene = \"arm\""), 13, "scene = \"arm\"\nsceen = \"rig\"");
  const auto e = config_error_of([&] { parse_scenario(text, "s.toml"); });
  EXPECT_EQ(e.line(), 8);
  EXPECT_EQ(e.key(), "truth.sceen");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
}

TEST(Scenario, GivenUnknownJointWhenParsedThenErrorListsJoints) {
  std::string text = kHold;
  text.replace(text.find("elbow_flexion"), 13, "knee_flexion");
  const auto e = config_error_of([&] { parse_scenario(text, "s.toml"); });
  EXPECT_EQ(e.key(), "motion.joints.knee_flexion");
  EXPECT_NE(std::string(e.what()).find("forearm_pronation"), std::string::npos) << e.what();
}

TEST(Scenario, GivenRigMotionOnArmSceneWhenParsedThenError) {
  const char* text = "[scenario]\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"rig_swing\"\n";
  const auto e = config_error_of([&] { parse_scenario(text, "s.toml"); });
  EXPECT_EQ(e.key(), "motion.kind");
}

TEST(Scenario, GivenRigScenarioWhenParsedThenStepperAndAxisRead) {
  const char* text = R"([scenario]
[truth]
scene = "rig"
[truth.rig]
axis = "y"
[truth.rig.stepper]
microsteps = 8
holding_torque = "300 mN m"
rotor_inertia = "57 g cm^2"
[motion]
kind = "rig_swing"
amplitude = "30 deg"
cycles = 2
)";
  const Scenario sc = parse_scenario(text, "rig.toml");
  EXPECT_EQ(sc.name, "rig");  // the file's stem
  EXPECT_EQ(sc.truth.rig.axis, models::RigAxis::kY);
  EXPECT_EQ(sc.truth.rig.stepper.microsteps, 8);
  EXPECT_DOUBLE_EQ(sc.truth.rig.stepper.holding_torque_Nm, 0.3);
  EXPECT_NEAR(sc.truth.rig.stepper.rotor_inertia_kgm2, 5.7e-6, 1e-18);
  EXPECT_EQ(std::get<sim::RigSwing>(sc.truth.motion).cycles, 2);
}

// GIVEN a ramp without [scenario] duration, then the same with one
// WHEN parsed THEN the run lasts the motion's natural length, hold_before + (to - from) / rate +
// blend + hold_after = 1 + 30 / 10 + 0.4 + 0.5 = 4.9 s, or the duration given
TEST(Scenario, GivenARampWhenParsedThenTheRunLastsItsNaturalLengthOrTheDuration) {
  const std::string ramp =
      "[truth]\nscene = \"arm\"\n[motion]\nkind = \"elbow_ramp\"\nrate = \"10 deg/s\"\n"
      "from = \"0 deg\"\nto = \"30 deg\"\nhold_before = \"1 s\"\nhold_after = \"0.5 s\"\n"
      "blend = \"0.4 s\"\n";
  EXPECT_NEAR(run_duration_s(parse_scenario("[scenario]\n" + ramp, "r.toml")), 4.9, 1e-9);
  EXPECT_DOUBLE_EQ(
      run_duration_s(parse_scenario("[scenario]\nduration = \"3 s\"\n" + ramp, "r.toml")), 3.0);
}

// GIVEN names that are not one plain directory name WHEN parsed THEN each is refused at the
// name's line; a plain one with spaces and dots is kept
TEST(Scenario, GivenANameThatIsNoPlainDirectoryNameWhenParsedThenRefused) {
  auto with_name = [](const std::string& name) {
    return parse_scenario("[scenario]\nname = \"" + name +
                              "\"\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"rest\"\n",
                          "n.toml");
  };
  for (const std::string bad : {"", ".", "..", "../x", "a/b", "a\\\\b", "/abs", "tab\\there"}) {
    const auto e = config_error_of([&] { with_name(bad); });
    EXPECT_EQ(e.line(), 2) << bad << ": " << e.what();
    EXPECT_EQ(e.key(), "scenario.name") << bad << ": " << e.what();
  }
  EXPECT_EQ(with_name("elbow 10.5 dps").name, "elbow 10.5 dps");
}

TEST(Scenario, GivenMissingFileWhenLoadedThenErrorNamesIt) {
  const auto e = config_error_of([&] { load_scenario("no/such/file.toml"); });
  EXPECT_EQ(e.file(), "no/such/file.toml");
}

TEST(Scenario, GivenEveryShippedScenarioWhenLoadedThenValid) {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator("experiments/scenarios")) {
    if (f.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_scenario(f.path().string())) << f.path();
    ++n;
  }
  EXPECT_GE(n, 10);
}

// The default model comes from the data directory (sim/io/data_dir.hpp) when the working
// directory has no models/arm.urdf; an arm scenario without it names the path and the way out.
TEST(Scenario, GivenADataDirectoryWithoutTheArmWhenAnArmScenarioIsParsedThenErrorNamesThePath) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "armtwin_scenario_no_model";
  fs::remove_all(dir);
  fs::create_directories(dir / "data");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);  // no models/ here
  ASSERT_EQ(::setenv("ARMTWIN_DATA_DIR", (dir / "data").c_str(), 1), 0);
  // GIVEN kHold without its urdf key (scene = "arm" on line 7), and a rig scenario
  std::string arm = kHold;
  arm.erase(arm.find("urdf = "), std::string("urdf = \"models/arm.urdf\"\n").size());
  const std::string rig =
      "[scenario]\nname = \"r\"\n[truth]\nscene = \"rig\"\n[motion]\nkind = \"rig_swing\"\n"
      "amplitude = \"30 deg\"\ncycles = 1\n";
  // WHEN both are parsed
  const auto e = config_error_of([&] { parse_scenario(arm, "arm.toml"); });
  bool rig_ok = true;
  try {
    parse_scenario(rig, "rig.toml");
  } catch (const std::exception&) {
    rig_ok = false;
  }
  ::unsetenv("ARMTWIN_DATA_DIR");
  fs::current_path(cwd);
  // THEN the arm's names the scene key and the missing file; the rig needs no model
  EXPECT_EQ(e.key(), "truth.scene");
  EXPECT_EQ(e.line(), 7);
  EXPECT_NE(std::string(e.what()).find((dir / "data" / "models" / "arm.urdf").string()),
            std::string::npos)
      << e.what();
  EXPECT_TRUE(rig_ok);
}

}  // namespace
}  // namespace armtwin::experiments
