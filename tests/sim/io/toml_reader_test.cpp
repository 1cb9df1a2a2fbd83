#include "sim/io/toml_reader.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <numbers>

namespace armtwin::sim::io {
namespace {

toml::table parse(std::string_view text) {
  return toml::parse(text, std::string_view("inline.toml"));
}

using ::armtwin::test::config_error_of;

TEST(TableReader, GivenUnknownKeyWhenFinishedThenErrorNamesFileLineAndKey) {
  const auto t = parse("[motion]\nrate = \"5 deg/s\"\nraet = 3\n");
  TableReader root(t, "s.toml", "");
  auto motion = root.sub("motion");
  ASSERT_TRUE(motion);
  EXPECT_DOUBLE_EQ(motion->quantity("rate", Dimension::kAngularRate), 5.0 * std::numbers::pi / 180);
  const auto e = config_error_of([&] { motion->finish(); });
  EXPECT_EQ(e.file(), "s.toml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "motion.raet");
  EXPECT_NE(std::string(e.what()).find("s.toml:3:"), std::string::npos) << e.what();
}

TEST(TableReader, GivenWrongUnitWhenReadThenErrorAtItsLine) {
  const auto t = parse("a = 1\n\nduration = \"10 deg\"\n");
  TableReader root(t, "s.toml", "");
  const auto e = config_error_of([&] { root.quantity("duration", Dimension::kTime); });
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
  const auto e = config_error_of([&] { truth->string("urdf"); });
  EXPECT_NE(std::string(e.what()).find("truth.urdf"), std::string::npos) << e.what();
}

TEST(TableReader, GivenChoiceOutsideSetWhenReadThenErrorListsChoices) {
  const auto t = parse("scene = \"table\"\n");
  TableReader root(t, "s.toml", "");
  const auto e = config_error_of([&] { root.choice("scene", {"arm", "rig"}); });
  EXPECT_NE(std::string(e.what()).find("\"arm\", \"rig\""), std::string::npos) << e.what();
}

TEST(TableReader, GivenVectorWithBadElementWhenReadThenErrorAtElement) {
  const auto t = parse("m = [\"1 uT\",\n \"2 uT\",\n \"3 deg\"]\n");
  TableReader root(t, "s.toml", "");
  const auto e = config_error_of([&] { root.vector3("m", Dimension::kMagneticField); });
  EXPECT_EQ(e.line(), 3);
  const auto ok = parse("m = [\"1 uT\", \"-2 nT\", \"0.5 G\"]\n");
  TableReader r2(ok, "s.toml", "");
  const Eigen::Vector3d v = r2.vector3("m", Dimension::kMagneticField);
  EXPECT_DOUBLE_EQ(v.x(), 1.0);
  EXPECT_DOUBLE_EQ(v.y(), -2e-3);
  EXPECT_DOUBLE_EQ(v.z(), 50.0);
}

// GIVEN a key on line 3 whose value starts at column 14, in a table on line 2
// WHEN its position is asked for THEN line and column are the file's; an absent key gives the
// table's own line.
TEST(TableReader, GivenKeysWhenTheirPositionIsAskedThenItIsTheFilesLineAndColumn) {
  const auto t = parse("\n[gate]\n    metric = \"/a\"\n");
  TableReader root(t, "g.toml", "");
  auto gate = root.sub("gate");
  ASSERT_TRUE(gate);
  EXPECT_EQ(gate->line("metric"), 3);
  EXPECT_EQ(gate->column("metric"), 14);  // the value: `    metric = ` is 13 characters
  EXPECT_EQ(gate->line(), 2);
  EXPECT_EQ(gate->line("absent"), 2);
}

// GIVEN a path written relative to the file, a file that exists beside it
// WHEN read with path() THEN it is resolved against the file's folder; a path that exists
// nowhere is kept as written.
TEST(TableReader, GivenARelativePathWhenReadThenItIsResolvedAgainstTheFile) {
  const std::string dir = ::testing::TempDir() + "/reader_path_test";
  std::filesystem::create_directories(dir);
  {
    FILE* f = std::fopen((dir + "/beside.toml").c_str(), "w");
    std::fputs("x = 1\n", f);
    std::fclose(f);
  }
  const auto t = parse("a = \"beside.toml\"\nb = \"no_such_file.toml\"\n");
  TableReader root(t, dir + "/g.toml", "");
  EXPECT_EQ(root.path("a"), dir + "/beside.toml");
  EXPECT_EQ(root.path("b"), "no_such_file.toml");
  EXPECT_EQ(root.path("c", ""), "");
  root.finish();
}

// GIVEN a table with a key outside the allowed list on line 3
// WHEN checked with only() THEN "unknown key" names line 3, the key's column and the key; with
// the key allowed, nothing is thrown.
TEST(TableReader, GivenAKeyOutsideTheAllowedWhenCheckedThenUnknownKeyAtTheKey) {
  const auto t = parse("[train]\nlog = \"a.csv\"\n  wieght = 2\n");
  TableReader root(t, "t.toml", "");
  auto train = root.sub("train");
  ASSERT_TRUE(train);
  const auto e = config_error_of([&] { train->only({"log", "weight"}); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 3);  // the key, after its indent
  EXPECT_EQ(e.key(), "train.wieght");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
  train->only({"log", "wieght"});
}

// GIVEN one [a.b] table, an array of [[a.b]] tables, and an array with a number in it
// WHEN read with tables() THEN one reader, one reader per table named a.b[i], and an error at
// the number's line.
TEST(TableReader, GivenOneTableOrAnArrayOfThemWhenReadThenOneReaderEach) {
  const auto one = parse("[a.b]\nx = 1\n");
  TableReader r1(one, "s.toml", "");
  auto a1 = r1.sub("a");
  const auto t1 = a1->tables("b");
  ASSERT_EQ(t1.size(), 1u);
  EXPECT_EQ(t1[0].dotted("x"), "a.b.x");
  const auto many = parse("[[a.b]]\nx = 1\n[[a.b]]\nx = 2\n");
  TableReader r2(many, "s.toml", "");
  auto a2 = r2.sub("a");
  auto t2 = a2->tables("b");
  ASSERT_EQ(t2.size(), 2u);
  EXPECT_EQ(t2[1].dotted("x"), "a.b[1].x");
  EXPECT_EQ(t2[1].integer("x"), 2);
  EXPECT_EQ(t2[1].line(), 3);
  a2->finish();  // `b` was read
  const auto bad = parse("b = [\n{ x = 1 },\n3]\n");
  TableReader r3(bad, "s.toml", "");
  const auto e = config_error_of([&] { r3.tables("b"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "b[1]");
}

TEST(ParseTomlFile, GivenSyntaxErrorWhenParsedThenConfigErrorWithLine) {
  const std::string path = ::testing::TempDir() + "/bad_syntax.toml";
  {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("a = 1\nb = = 2\n", f);
    std::fclose(f);
  }
  const auto e = config_error_of([&] { parse_toml_file(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), 2);
}

}  // namespace
}  // namespace armtwin::sim::io
