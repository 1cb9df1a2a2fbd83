// The data directory: ARMTWIN_DATA_DIR first, then an installed <prefix>/share/armtwin beside the
// program's <prefix>/bin, then the source tree; the BROAD trials follow the data directory.
#include "sim/io/data_dir.hpp"

#include "tests/support/test_files.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace armtwin::sim::io {
namespace {

namespace fs = std::filesystem;
using test::test_dir;

TEST(DataDir, GivenTheVariableSetWhenFindingThenItWinsOverAnInstalledDirectory) {
  // GIVEN a prefix with bin/ and share/armtwin/, and ARMTWIN_DATA_DIR naming another directory
  const fs::path prefix = test_dir("data_dir", true);
  fs::create_directories(prefix / "bin");
  fs::create_directories(prefix / "share" / "armtwin");
  // WHEN the directory is looked up for a program in that prefix
  const std::string dir =
      find_data_dir("/somewhere/else", (prefix / "bin" / "armtwin").string(), "/src");
  // THEN the variable's value is taken as given
  EXPECT_EQ(dir, "/somewhere/else");
}

TEST(DataDir, GivenAnInstalledPrefixWhenFindingThenShareArmtwinBesideBinIsTaken) {
  // GIVEN <prefix>/bin/armtwin and <prefix>/share/armtwin, no variable
  const fs::path prefix = test_dir("data_dir", true);
  fs::create_directories(prefix / "bin");
  fs::create_directories(prefix / "share" / "armtwin");
  // WHEN the directory is looked up, with the variable unset and with it empty
  const std::string unset = find_data_dir(nullptr, (prefix / "bin" / "armtwin").string(), "/src");
  const std::string empty = find_data_dir("", (prefix / "bin" / "armtwin").string(), "/src");
  // THEN both are <prefix>/share/armtwin, written without "bin/.."
  EXPECT_EQ(unset, (prefix / "share" / "armtwin").string());
  EXPECT_EQ(empty, unset);
}

TEST(DataDir, GivenNoInstalledDirectoryWhenFindingThenTheSourceTreeIsTaken) {
  // GIVEN a program in a build tree: <dir>/armtwin with no ../share/armtwin
  const fs::path build = test_dir("data_dir", true) / "build";
  fs::create_directories(build);
  // WHEN the directory is looked up without the variable
  // THEN it is the source tree given
  EXPECT_EQ(find_data_dir(nullptr, (build / "armtwin").string(), "/src"), "/src");
  EXPECT_EQ(find_data_dir(nullptr, "", "/src"), "/src");
}

TEST(DataDir, GivenThisTestInTheBuildTreeWhenAskingThenTheRepositoryFilesAreFound) {
  // GIVEN this test program, run from the build tree without ARMTWIN_DATA_DIR
  ::unsetenv("ARMTWIN_DATA_DIR");
  // WHEN the data paths of the arm's model and the extracted BROAD trials are asked for
  const std::string urdf = data_path("models/arm.urdf");
  const std::string broad = broad_dir();
  // THEN they are the source tree's file and the build's extraction (the build tree is not the
  // source tree: data/broad is not a folder of the repository)
  EXPECT_EQ(data_dir(), source_dir());
  EXPECT_EQ(urdf, source_dir() + "/models/arm.urdf");
  EXPECT_TRUE(fs::exists(urdf));
  EXPECT_TRUE(fs::exists(fs::path(broad) / "33_disturbed_attached_magnet_2cm.csv")) << broad;
  EXPECT_FALSE(fs::exists(fs::path(source_dir()) / "data" / "broad"));
}

TEST(DataDir, GivenTheVariableSetWhenAskingThenDataAndTrialsComeFromIt) {
  // GIVEN ARMTWIN_DATA_DIR set to a directory of this test's
  const fs::path dir = test_dir("data_dir", true);
  ASSERT_EQ(::setenv("ARMTWIN_DATA_DIR", dir.c_str(), 1), 0);
  // WHEN the paths are asked for
  const std::string data = data_dir();
  const std::string urdf = data_path("models/arm.urdf");
  const std::string broad = broad_dir();
  ::unsetenv("ARMTWIN_DATA_DIR");
  // THEN every one is under that directory, the trials in its data/broad
  EXPECT_EQ(data, dir.string());
  EXPECT_EQ(urdf, (dir / "models" / "arm.urdf").string());
  EXPECT_EQ(broad, (dir / "data" / "broad").string());
}

}  // namespace
}  // namespace armtwin::sim::io
