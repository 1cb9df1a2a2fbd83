// The suite's speed and options: one recorded truth per scenario shared by its runs (the results
// unchanged), `--fusion FILE` over every run's scenario, the confidence interval of a mean, and
// stills from a run's truth.csv.
#include "experiments/suite/report.hpp"
#include "experiments/suite/suite.hpp"
#include "tests/experiments/suite/suite_test_util.hpp"
#include "tests/support/test_files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace armtwin::experiments;
using namespace armtwin::experiments::suite;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

fs::path temp_dir(const std::string& name) {
  return armtwin::test::test_dir("suite_truth_test_" + name, true);
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

const std::string kScenarios = std::string(ARMTWIN_SOURCE_DIR) + "/experiments/scenarios";

// Static, rig and tracking (a random motion: its truth follows the seed), a few seconds each;
// `extra` goes into every experiment's [experiment.set].
std::string small_suite(const std::string& extra = "") {
  auto exp = [&](const std::string& id, const std::string& kind, const std::string& file,
                 const std::string& shorter) {
    return "[[experiment]]\nid = \"" + id + "\"\nkind = \"" + kind + "\"\nscenario = \"" +
           kScenarios + "/" + file + "\"\n[experiment.set]\n" + extra + "\n[experiment.short]\n" +
           shorter + "\n";
  };
  return "[suite]\nseeds = 2\nshort_seeds = 2\n" +
         exp("static", "static", "static.toml", "\"scenario.duration\" = \"3 s\"") +
         exp("rig", "rig", "rig_yaw.toml",
             "\"motion.cycles\" = 1\n\"scoring.window\" = [\"1.5 s\", \"3 s\"]") +
         exp("tracking", "tracking", "arm_tracking.toml",
             "\"motion.duration\" = \"3 s\"\n\"scoring.window\" = [\"2 s\", \"3 s\"]");
}

SuiteOptions options(const fs::path& def, const fs::path& out) {
  SuiteOptions o = short_run_options(def, out);
  o.algorithms = {"paper"};
  return o;
}

// A run's metrics without what names its directory or times it.
std::string metrics_text(const SuiteRun& r) {
  RunResult res = r.result;
  res.wall_s = 0.0;
  return res.to_json().dump();
}

}  // namespace

TEST(SuiteSharedTruth, GivenRunsOfOneScenarioWhenTheyShareATruthThenEveryResultIsUnchanged) {
  // GIVEN a suite of 3 experiments x 2 seeds, each run as defined and with the paper's filter
  const fs::path d = temp_dir("shared");
  write(d / "suite.toml", small_suite());
  // WHEN it runs sharing truths and generating each run's own
  SuiteOptions shared = options(d / "suite.toml", d / "shared");
  SuiteOptions own = options(d / "suite.toml", d / "own");
  own.share_truth = false;
  const SuiteResult a = run_suite(shared);
  const SuiteResult b = run_suite(own);
  // THEN static and rig need one truth each and tracking one per seed, against one per run
  EXPECT_EQ(a.runs_executed, 12u);
  EXPECT_EQ(a.truths_generated, 4u);
  EXPECT_EQ(b.truths_generated, 12u);
  // THEN the summary, the tables and every run's series and truth are byte-identical
  EXPECT_EQ(read(d / "shared/summary.json"), read(d / "own/summary.json"));
  EXPECT_EQ(read(d / "shared/tables/tables.md"), read(d / "own/tables/tables.md"));
  size_t compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(d / "shared")) {
    const std::string name = e.path().filename().string();
    if (name != "series.csv" && name != "truth.csv") continue;
    const fs::path other = d / "own" / fs::relative(e.path(), d / "shared");
    EXPECT_EQ(read(e.path()), read(other)) << e.path();
    ++compared;
  }
  EXPECT_EQ(compared, 24u);
  fs::remove_all(d);
}

TEST(SuiteFusionFile, GivenAFusionFileWhenTheSuiteRunsThenRunsEqualScenariosWithItsKeysWrittenIn) {
  // GIVEN a [fusion] file with another Mahony gain, and the same key written into the scenarios
  const fs::path d = temp_dir("fusion");
  write(d / "suite.toml", small_suite());
  write(d / "suite_kp.toml", small_suite("\"fusion.kp\" = 3.0"));
  write(d / "kp.toml", "[fusion]\nkp = 3.0\n");
  // WHEN the suite runs with the defaults, with --fusion and with the keys in its scenarios
  SuiteOptions plain = options(d / "suite.toml", d / "plain");
  SuiteOptions file = options(d / "suite.toml", d / "file");
  file.fusion_file = (d / "kp.toml").string();
  SuiteOptions written = options(d / "suite_kp.toml", d / "written");
  const SuiteResult a = run_suite(plain), b = run_suite(file), c = run_suite(written);
  // THEN every run with the file differs from the default and equals its written-in twin, the
  // paper's filter as well (the file goes over the preset like the scenario's own keys)
  ASSERT_EQ(b.runs.size(), a.runs.size());
  ASSERT_EQ(b.runs.size(), c.runs.size());
  for (size_t i = 0; i < b.runs.size(); ++i) {
    EXPECT_NE(metrics_text(b.runs[i]), metrics_text(a.runs[i])) << b.runs[i].dir;
    EXPECT_EQ(metrics_text(b.runs[i]), metrics_text(c.runs[i])) << b.runs[i].dir;
  }
  ASSERT_EQ(b.algorithm_runs.size(), c.algorithm_runs.size());
  for (size_t i = 0; i < b.algorithm_runs.size(); ++i)
    EXPECT_EQ(metrics_text(b.algorithm_runs[i]), metrics_text(c.algorithm_runs[i]));
  // THEN the file is kept beside the report and named in its notes
  EXPECT_EQ(read(d / "file/fusion.toml"), read(d / "kp.toml"));
  bool noted = false;
  for (const auto& n : b.notes) noted = noted || n.find((d / "kp.toml").string()) != std::string::npos;
  EXPECT_TRUE(noted);
  fs::remove_all(d);
}

TEST(SuiteFusionFile, GivenAFusionFileWithAnUnknownKeyWhenTheSuiteStartsThenItFailsNamingIt) {
  const fs::path d = temp_dir("fusion_bad");
  write(d / "suite.toml", small_suite());
  write(d / "bad.toml", "[fusion]\nkq = 3.0\n");
  SuiteOptions o = options(d / "suite.toml", d / "out");
  o.fusion_file = (d / "bad.toml").string();
  try {
    (void)run_suite(o);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.toml"), std::string::npos) << what;
    EXPECT_NE(what.find("kq"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(d / "out/runs"));  // nothing ran
  fs::remove_all(d);
}

TEST(SuiteCommand, GivenABadFusionFileOnTheCommandLineWhenRunThenItExitsTwoNamingTheKey) {
  const fs::path d = temp_dir("fusion_cli");
  write(d / "suite.toml", small_suite());
  write(d / "bad.toml", "[fusion]\nkp = -1.0\n");
  const std::string cmd = std::string(ARMTWIN_SUITE_DRIVER) + " suite --suite " +
                          (d / "suite.toml").string() + " --short --no-plots --no-stills --fusion " +
                          (d / "bad.toml").string() + " --out " + (d / "out").string() + " > " +
                          (d / "log").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string log = read(d / "log");
  EXPECT_NE(log.find("bad.toml:2"), std::string::npos) << log;
  EXPECT_NE(log.find("kp"), std::string::npos) << log;
  fs::remove_all(d);
}

TEST(ConfidenceInterval, GivenDegreesOfFreedomWhenTheQuantileIsTakenThenItMatchesPublishedTables) {
  // Student's t, 97.5 % (two-sided 95 %), from the standard tables (NIST/SEMATECH e-Handbook,
  // 1.3.6.7.2), and the normal distribution's 1.95996 in the limit.
  const std::pair<int, double> table[] = {{1, 12.706}, {2, 4.303},  {3, 3.182},  {4, 2.776},
                                          {5, 2.571},  {9, 2.262},  {10, 2.228}, {19, 2.093},
                                          {29, 2.045}, {30, 2.042}, {100, 1.984}};
  for (const auto& [dof, t] : table) EXPECT_NEAR(student_t_975(dof), t, 5e-4) << dof;
  EXPECT_NEAR(student_t_975(100000), 1.95996, 1e-4);
  // The half width of 20 draws with std 2: t(19) * 2 / sqrt(20).
  EXPECT_NEAR(ci95_half_width(2.0, 20), 2.093 * 2.0 / std::sqrt(20.0), 1e-3);
  EXPECT_EQ(ci95_half_width(2.0, 1), 0.0);
}

TEST(SuiteStill, GivenARunsTruthCsvWhenItsStillIsRenderedThenItEqualsTheOneFromThePhysics) {
  // GIVEN a finished static run (with its truth.csv)
  const fs::path d = temp_dir("still");
  write(d / "suite.toml", small_suite());
  SuiteOptions o = options(d / "suite.toml", d / "out");
  o.experiments = {"rig"};
  o.algorithms = {"none"};
  (void)run_suite(o);
  const std::string run = (d / "out/runs/rig/seed_0").string();
  // WHEN its still is rendered from truth.csv and, without it, from the physics run again
  std::string why;
  if (!render_run_still(run, 2.0, (d / "csv.png").string(), why)) GTEST_SKIP() << why;
  fs::rename(run + "/truth.csv", run + "/truth.csv.moved");
  ASSERT_TRUE(render_run_still(run, 2.0, (d / "physics.png").string(), why)) << why;
  // THEN the two images are byte-identical
  EXPECT_GT(read(d / "csv.png").size(), 1000u);
  EXPECT_EQ(read(d / "csv.png"), read(d / "physics.png"));
  fs::remove_all(d);
}
