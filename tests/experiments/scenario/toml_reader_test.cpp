#include "experiments/scenario/toml_reader.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace armtwin::experiments {
namespace {

toml::table parse(std::string_view text) {
  return toml::parse(text, std::string_view("inline.toml"));
}

// Runs `f` and returns the ScenarioError it throws (fails the test if it throws nothing).
template <typename F>
ScenarioError error_of(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "no ScenarioError thrown";
  return ScenarioError("", 0, 0, "", "");
}

TEST(TableReader, GivenUnknownKeyWhenFinishedThenErrorNamesFileLineAndKey) {
  const auto t = parse("[motion]\nrate = \"5 deg/s\"\nraet = 3\n");
  TableReader root(t, "s.toml", "");
  auto motion = root.sub("motion");
  ASSERT_TRUE(motion);
  EXPECT_DOUBLE_EQ(motion->quantity("rate", Dimension::kAngularRate), 5.0 * std::numbers::pi / 180);
  const auto e = error_of([&] { motion->finish(); });
  EXPECT_EQ(e.file(), "s.toml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "motion.raet");
  EXPECT_NE(std::string(e.what()).find("s.toml:3:"), std::string::npos) << e.what();
}

TEST(TableReader, GivenWrongUnitWhenReadThenErrorAtItsLine) {
  const auto t = parse("a = 1\n\nduration = \"10 deg\"\n");
  TableReader root(t, "s.toml", "");
  const auto e = error_of([&] { root.quantity("duration", Dimension::kTime); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "duration");
}

TEST(TableReader, GivenAbsentKeyWithFallbackWhenReadThenFallbackAndNoError) {
  const auto t = parse("x = 2\n");
  TableReader root(t, "s.toml", "");
  EXPECT_DOUBLE_EQ(root.quantity("dt", Dimension::kTime, 1e-3), 1e-3);
  EXPECT_EQ(root.integer("x"), 2);
  root.finish();
}

TEST(TableReader, GivenMissingRequiredKeyWhenReadThenErrorNamesIt) {
  const auto t = parse("[truth]\nscene = \"arm\"\n");
  TableReader root(t, "s.toml", "");
  auto truth = root.sub("truth");
  const auto e = error_of([&] { truth->string("urdf"); });
  EXPECT_NE(std::string(e.what()).find("truth.urdf"), std::string::npos) << e.what();
}

TEST(TableReader, GivenChoiceOutsideSetWhenReadThenErrorListsChoices) {
  const auto t = parse("scene = \"table\"\n");
  TableReader root(t, "s.toml", "");
  const auto e = error_of([&] { root.choice("scene", {"arm", "rig"}); });
  EXPECT_NE(std::string(e.what()).find("\"arm\", \"rig\""), std::string::npos) << e.what();
}

TEST(TableReader, GivenVectorWithBadElementWhenReadThenErrorAtElement) {
  const auto t = parse("m = [\"1 uT\",\n \"2 uT\",\n \"3 deg\"]\n");
  TableReader root(t, "s.toml", "");
  const auto e = error_of([&] { root.vector3("m", Dimension::kMagneticField); });
  EXPECT_EQ(e.line(), 3);
  const auto ok = parse("m = [\"1 uT\", \"-2 nT\", \"0.5 G\"]\n");
  TableReader r2(ok, "s.toml", "");
  const Eigen::Vector3d v = r2.vector3("m", Dimension::kMagneticField);
  EXPECT_DOUBLE_EQ(v.x(), 1.0);
  EXPECT_DOUBLE_EQ(v.y(), -2e-3);
  EXPECT_DOUBLE_EQ(v.z(), 50.0);
}

TEST(ParseTomlFile, GivenSyntaxErrorWhenParsedThenScenarioErrorWithLine) {
  const std::string path = ::testing::TempDir() + "/bad_syntax.toml";
  {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("a = 1\nb = = 2\n", f);
    std::fclose(f);
  }
  const auto e = error_of([&] { parse_toml_file(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), 2);
}

}  // namespace
}  // namespace armtwin::experiments
