// The experiment suite: its definition file, the scenarios it generates, the tables' statistics,
// and an end-to-end run in a short configuration that must write every artefact.
#include "experiments/suite/suite.hpp"
#include "experiments/suite/tables.hpp"
#include "tests/experiments/suite/suite_test_util.hpp"
#include "tests/support/test_files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <set>

namespace fs = std::filesystem;
using namespace armtwin::experiments;
using namespace armtwin::experiments::suite;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string read(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

fs::path temp_dir(const std::string& name) {
  return ::armtwin::test::fresh_process_dir("suite_test_", name);
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream o(p);
  o << text;
}

bool is_png(const fs::path& p) {
  const std::string s = read(p.string());
  return s.size() > 100 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

const std::string kScenarios = std::string(ARMTWIN_SOURCE_DIR) + "/experiments/scenarios";

// A small suite: every experiment kind, runs of a few seconds.
std::string tiny_suite() {
  return "[suite]\nseeds = 2\nshort_seeds = 2\n"
         "[[experiment]]\nid = \"static\"\nkind = \"static\"\ntitle = \"Static\"\n"
         "scenario = \"" +
         kScenarios +
         "/static.toml\"\n"
         "[experiment.short]\n\"scenario.duration\" = \"3 s\"\n"
         "[[experiment]]\nid = \"rig\"\nkind = \"rig\"\n"
         "[experiment.short]\n\"motion.cycles\" = 1\n\"scoring.window\" = [\"1.5 s\", \"3 s\"]\n"
         "[[experiment.point]]\nlabel = \"yaw\"\nscenario = \"" +
         kScenarios +
         "/rig_yaw.toml\"\n"
         "[[experiment]]\nid = \"elbow\"\nkind = \"elbow\"\n"
         "scenario = \"" +
         kScenarios +
         "/elbow_03dps.toml\"\n"
         "[experiment.short]\n\"motion.to\" = \"10 deg\"\n\"motion.hold_after\" = \"0.5 s\"\n"
         "[experiment.paper]\n\"forearm.pitch\" = [0.86]\n"
         "[[experiment.point]]\nlabel = \"10 deg/s\"\nset = { \"motion.rate\" = \"10 deg/s\" }\n"
         "[[experiment]]\nid = \"gonio\"\nkind = \"goniometer\"\nangle = \"pitch\"\nsign = -1\n"
         "scenario = \"" +
         kScenarios +
         "/goniometer_pitch.toml\"\n"
         "[experiment.short]\n\"motion.duration\" = \"2.5 s\"\n\"scoring.window\" = [\"2 s\", "
         "\"2.5 s\"]\n"
         "[[experiment.point]]\nlabel = \"30 deg\"\n"
         "set = { \"motion.joints.shoulder_flexion\" = \"30 deg\" }\n"
         "forearm = { set = 30, paper = [28.46, 29.31] }\n"
         "upper_arm = { set = 30, paper = [28.41, 29.23] }\n"
         "[[experiment]]\nid = \"tracking\"\nkind = \"tracking\"\n"
         "scenario = \"" +
         kScenarios +
         "/arm_tracking.toml\"\n"
         "[experiment.short]\n\"motion.duration\" = \"3 s\"\n\"scoring.window\" = [\"2 s\", \"3 "
         "s\"]\n";
}

}  // namespace

TEST(SuiteDefinition, GivenTheShippedSuiteWhenLoadedThenEveryPaperExperimentIsThere) {
  const SuiteDefinition def = load_suite_definition(default_suite_path());
  std::set<std::string> ids;
  for (const auto& e : def.experiments) ids.insert(e.id);
  for (const char* want : {"static", "rig", "elbow", "goniometer_pitch", "goniometer_yaw",
                           "goniometer_roll", "tracking"})
    EXPECT_TRUE(ids.count(want)) << want;
  // Every generated scenario of every experiment is a valid scenario file, in both configurations.
  for (size_t e = 0; e < def.experiments.size(); ++e)
    for (size_t p = 0; p < def.experiments[e].points.size(); ++p)
      for (bool short_run : {false, true}) {
        const std::string text = generate_scenario_text(def, e, p, 1, short_run);
        EXPECT_NO_THROW((void)parse_scenario(text, def.experiments[e].id + ".toml"))
            << def.experiments[e].id << " point " << p << (short_run ? " short" : "");
      }
}

TEST(SuiteDefinition, GivenOverridesWhenAScenarioIsGeneratedThenTheyAndTheSeedLandInIt) {
  const fs::path d = temp_dir("overrides");
  write(d / "s.toml",
        "[[experiment]]\nid = \"e\"\nkind = \"elbow\"\nscenario = \"" + kScenarios +
            "/elbow_03dps.toml\"\n[experiment.set]\n\"motion.to\" = \"40 deg\"\n"
            "[experiment.short]\n\"motion.to\" = \"20 deg\"\n"
            "[[experiment.point]]\nlabel = \"7 deg/s\"\nset = { \"motion.rate\" = \"7 deg/s\" }\n");
  const SuiteDefinition def = load_suite_definition((d / "s.toml").string());
  const Scenario base = load_scenario(kScenarios + "/elbow_03dps.toml");
  const Scenario sc = parse_scenario(generate_scenario_text(def, 0, 0, 3, false), "gen.toml");
  EXPECT_EQ(sc.seed, base.seed + 3);
  const auto& ramp = std::get<armtwin::sim::ElbowRamp>(sc.truth.motion);
  EXPECT_NEAR(ramp.rate_rad_s, 7.0 * kDeg, 1e-12);
  EXPECT_NEAR(ramp.to_rad, 40.0 * kDeg, 1e-12);
  const Scenario sh = parse_scenario(generate_scenario_text(def, 0, 0, 0, true), "gen.toml");
  EXPECT_EQ(sh.seed, base.seed);
  EXPECT_NEAR(std::get<armtwin::sim::ElbowRamp>(sh.truth.motion).to_rad, 20.0 * kDeg, 1e-12);
  fs::remove_all(d);
}

TEST(SuiteDefinition, GivenAMisspelledKeyWhenLoadedThenTheErrorNamesFileLineAndKey) {
  const fs::path d = temp_dir("badkey");
  write(d / "s.toml",
        "[suite]\nseeds = 2\n\n[[experiment]]\nid = \"e\"\nkind = \"static\"\nscenaro = "
        "\"x.toml\"\n");
  try {
    (void)load_suite_definition((d / "s.toml").string());
    FAIL() << "no error";
  } catch (const std::exception& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("s.toml:7"), std::string::npos) << w;
    EXPECT_NE(w.find("scenaro"), std::string::npos) << w;
  }
  fs::remove_all(d);
}

TEST(SuiteDefinition, GivenBadSweepOrFusionSetKeysWhenLoadedThenEachErrorNamesFileLineAndKey) {
  // GIVEN a valid rig experiment, and [suite] tables each holding one bad value
  const fs::path d = temp_dir("badsweep");
  write(d / "fusion.toml", "[fusion]\nkp = 1.0\n");
  const std::string experiments =
      "\n[[experiment]]\nid = \"rig\"\nkind = \"rig\"\nscenario = \"" + kScenarios +
      "/rig_pitch.toml\"\n[[experiment]]\nid = \"still\"\nkind = \"static\"\nscenario = \"" +
      kScenarios + "/static.toml\"\n";
  struct Case {
    std::string suite, line, key, words;
  };
  const std::vector<Case> cases = {
      {"[suite.ekf_sweep]\nexperiment = \"rig\"\nr0 = [1e-4, -1e-3]\n", "s.toml:3",
       "suite.ekf_sweep.r0", "positive numbers"},
      {"[suite.ekf_sweep]\nexperiment = \"rig\"\nq = []\n", "s.toml:3", "suite.ekf_sweep.q",
       "positive numbers"},
      {"[suite.ekf_sweep]\nexperiment = \"gone\"\n", "s.toml:2", "suite.ekf_sweep.experiment",
       "no experiment 'gone'"},
      {"[suite.ekf_sweep]\nexperiment = \"still\"\n", "s.toml:2",
       "suite.ekf_sweep.experiment", "not a rig experiment"},
      {"[suite.ekf_sweep]\nexperiment = \"rig\"\ngrid = 3\n", "s.toml:3", "grid", "grid"},
      {"[suite]\nfusion_sets = { paper = \"fusion.toml\" }\n", "s.toml:2", "paper",
       "cannot take the name of an algorithm"},
      {"[suite]\nalgorithms = [\"tuned\"]\n", "s.toml:2", "algorithms",
       "unknown algorithm 'tuned'"},
  };
  for (const Case& c : cases) {
    write(d / "s.toml", c.suite + experiments);
    try {
      (void)load_suite_definition((d / "s.toml").string());
      ADD_FAILURE() << "no error for:\n" << c.suite;
    } catch (const std::exception& e) {
      // THEN the file and line, the key and why
      const std::string w = e.what();
      EXPECT_NE(w.find(c.line), std::string::npos) << w;
      EXPECT_NE(w.find(c.key), std::string::npos) << w;
      EXPECT_NE(w.find(c.words), std::string::npos) << w;
    }
  }
  // AND a fusion set listed in algorithms is accepted with its resolved file
  write(d / "s.toml", "[suite]\nalgorithms = [\"tuned\"]\nfusion_sets = { tuned = \"fusion.toml\" }\n" +
                          experiments);
  const SuiteDefinition def = load_suite_definition((d / "s.toml").string());
  ASSERT_EQ(def.fusion_sets.count("tuned"), 1u);
  EXPECT_EQ(fs::path(def.fusion_sets.at("tuned")).filename(), "fusion.toml");
  fs::remove_all(d);
}

TEST(SuiteTables, GivenThreeSeedsWhenACellIsMadeThenItHoldsMeanAndSampleStd) {
  // 1, 2, 6: mean 3; squared deviations 4 + 1 + 9 = 14, / (3 - 1) = 7.
  const Cell c = Cell::of_values({1.0, 2.0, 6.0});
  EXPECT_DOUBLE_EQ(c.mean, 3.0);
  EXPECT_NEAR(c.std, std::sqrt(7.0), 1e-12);
  EXPECT_EQ(c.str(), "3.00 ± 2.65");
  EXPECT_EQ(Cell::of_value(0.78).str(), "0.78");
  Table t;
  t.columns = {"a", "b"};
  t.rows = {{Cell::of_text("x,y"), c}};
  EXPECT_EQ(t.csv(), "a,b,b std\n\"x,y\",3,2.64575\n");
}

// The whole chain in a short configuration: every artefact, numbers consistent with the runs.
TEST(Suite, GivenAShortSuiteWhenRunThenEveryArtefactIsWrittenAndConsistent) {
  const fs::path d = temp_dir("e2e");
  write(d / "tiny.toml", tiny_suite());
  const SuiteOptions o = short_run_options(d / "tiny.toml", d / "out", true);
  const SuiteResult r = run_suite(o);
  // 5 experiments, one point each, 2 seeds.
  ASSERT_EQ(r.runs.size(), 10u);
  const fs::path out = o.out_dir;
  for (const auto& run : r.runs) {
    for (const char* f : {"scenario.toml", "metrics.json", "series.csv"})
      EXPECT_TRUE(fs::exists(out / run.dir / f)) << run.dir << "/" << f;
    const auto m = nlohmann::json::parse(read((out / run.dir / "metrics.json").string()));
    EXPECT_EQ(m["seed"].get<uint64_t>(), run.seed);
    EXPECT_EQ(m["revision"], "test");
    // The run directory's scenario reproduces its seed: seed index i = base seed + i.
    EXPECT_EQ(load_scenario((out / run.dir / "scenario.toml").string()).seed, run.seed);
  }
  EXPECT_EQ(r.runs[1].seed, r.runs[0].seed + 1);
  for (const char* f : {"index.html", "summary.json", "tables/tables.md", "tables/elbow.csv",
                        "tables/gonio_forearm.csv", "tables/gonio_upper_arm.md", "tables/rig.csv",
                        "tables/static.md", "tables/tracking.csv", "plots/jobs.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // Every image the report shows exists and is a PNG; every experiment has its plots and still
  // (or the report says why there is none).
  const std::string html = read((out / "index.html").string());
  const std::regex img("<img src=\"([^\"]+)\"");
  int images = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator();
       ++it) {
    ++images;
    EXPECT_TRUE(is_png(out / (*it)[1].str())) << (*it)[1].str();
  }
  const auto summary = nlohmann::json::parse(read((out / "summary.json").string()));
  ASSERT_EQ(summary["experiments"].size(), 5u);
  int expected_images = 0;
  for (const auto& e : summary["experiments"]) {
    expected_images += static_cast<int>(e["plots"].size() + e["series_plots"].size());
    EXPECT_EQ(e["series_plots"].size(), 2u) << e["id"];
    if (e["still"].is_null()) {
      bool explained = false;
      for (const auto& n : summary["notes"])
        explained =
            explained || n.get<std::string>().find(e["id"].get<std::string>()) != std::string::npos;
      EXPECT_TRUE(explained) << e["id"];
    } else {
      ++expected_images;
    }
  }
  EXPECT_EQ(images, expected_images);
  // The goniometer table: the paper's numbers as given, our 'true' column the posed 30 deg of
  // shoulder flexion seen in the paper's convention (the node mounts are aligned: within 0.5 deg),
  // and ours = truth + the run's mean error, in the same convention (paper value = -pitch).
  const nlohmann::json* gonio = nullptr;
  for (const auto& e : summary["experiments"])
    if (e["id"] == "gonio") gonio = &e;
  ASSERT_NE(gonio, nullptr);
  const auto& fa = (*gonio)["tables"][0];
  EXPECT_EQ(fa["id"], "gonio_forearm");
  const auto& row = fa["rows"][0];
  EXPECT_DOUBLE_EQ(row[1]["mean"].get<double>(), 28.46);
  EXPECT_DOUBLE_EQ(row[2]["mean"].get<double>(), 29.31);
  EXPECT_NEAR(row[5]["mean"].get<double>(), 30.0, 0.5);
  for (int s = 0; s < 2; ++s) {
    const SuiteRun* run = nullptr;
    for (const auto& x : r.runs)
      if (x.dir.find("gonio") != std::string::npos && x.seed_index == s) run = &x;
    ASSERT_NE(run, nullptr);
    const auto m = nlohmann::json::parse(read((out / run->dir / "metrics.json").string()));
    const double err_after = m["nodes"]["forearm"]["after"]["pitch"]["mean_deg"].get<double>();
    const double truth = row[5]["values"][s].get<double>();
    EXPECT_NEAR(row[4]["values"][s].get<double>(), truth - err_after, 1e-6);
  }
  // The elbow table: our "after" cell is the mean of the runs' RMS errors of the forearm pitch.
  const nlohmann::json* elbow = nullptr;
  for (const auto& e : summary["experiments"])
    if (e["id"] == "elbow") elbow = &e;
  ASSERT_NE(elbow, nullptr);
  double sum = 0.0;
  for (const auto& x : r.runs)
    if (x.dir.find("elbow") != std::string::npos)
      sum += nlohmann::json::parse(read(
          (out / x.dir / "metrics.json").string()))["nodes"]["forearm"]["after"]["pitch"]["rms_deg"]
                 .get<double>();
  const auto& frow = (*elbow)["tables"][0]["rows"][0];
  EXPECT_EQ(frow[0], "forearm pitch");
  EXPECT_DOUBLE_EQ(frow[1]["mean"].get<double>(), 0.86);
  EXPECT_NEAR(frow[2]["mean"].get<double>(), sum / 2.0, 1e-9);
  fs::remove_all(d);
}

TEST(Suite, GivenAnExperimentWhoseForearmHasNoImuWhenRunThenTheSuiteFailsNamingTheRunsReason) {
  // GIVEN a suite of one static experiment whose scenario leaves the forearm without an IMU
  const fs::path d = temp_dir("failed_run");
  write(d / "no_imu.toml",
        "[scenario]\nname = \"no_imu\"\nseed = 1\n[truth]\nscene = \"arm\"\n[motion]\n"
        "kind = \"rest\"\nduration = \"3 s\"\n[[faults]]\nnode = \"forearm\"\n"
        "chip = \"icm20602\"\nkind = \"absent\"\n");
  write(d / "suite.toml", "[suite]\nseeds = 1\nshort_seeds = 1\n[[experiment]]\nid = \"static\"\n"
                          "kind = \"static\"\ntitle = \"Static\"\nscenario = \"" +
                              (d / "no_imu.toml").string() + "\"\n");
  const SuiteOptions o = short_run_options(d / "suite.toml", d / "out", true);
  // WHEN it runs THEN it stops with the run's reason instead of tabulating errors over nothing
  try {
    (void)run_suite(o);
    FAIL() << "a failed run was tabulated";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("the run failed: the forearm node never produced an attitude"),
              std::string::npos)
        << e.what();
  }
}

TEST(Suite, GivenTheSameCommandTwiceWhenRunThenTheSummaryIsByteIdentical) {
  const fs::path d = temp_dir("determinism");
  write(d / "tiny.toml", tiny_suite());
  std::string summaries[2];
  for (int i = 0; i < 2; ++i) {
    SuiteOptions o = short_run_options(d / "tiny.toml", d / ("out" + std::to_string(i)));
    o.experiments = {"static", "gonio"};
    o.jobs = i + 1;  // thread count must not matter
    (void)run_suite(o);
    summaries[i] = read(o.out_dir + "/summary.json");
  }
  EXPECT_FALSE(summaries[0].empty());
  EXPECT_EQ(summaries[0], summaries[1]);
  fs::remove_all(d);
}

TEST(SuiteCommand, GivenTheCommandLineWhenAnUnknownExperimentIsAskedThenItFailsNamingTheChoices) {
  const fs::path d = temp_dir("cli");
  write(d / "tiny.toml", tiny_suite());
  const std::string cmd = std::string(ARMTWIN_SUITE_DRIVER) + " suite --suite " +
                          (d / "tiny.toml").string() + " --experiments nope --out " +
                          (d / "out").string() + " > " + (d / "log").string() + " 2>&1";
  EXPECT_NE(std::system(cmd.c_str()), 0);
  const std::string log = read((d / "log").string());
  EXPECT_NE(log.find("no experiment 'nope'"), std::string::npos) << log;
  EXPECT_NE(log.find("static, rig, elbow, gonio, tracking"), std::string::npos) << log;
  fs::remove_all(d);
}

TEST(SuiteCommand, GivenTheCommandLineWhenRunShortThenTheReportIsWritten) {
  const fs::path d = temp_dir("cli_run");
  write(d / "tiny.toml", tiny_suite());
  const std::string cmd = std::string(ARMTWIN_SUITE_DRIVER) + " suite --suite " +
                          (d / "tiny.toml").string() +
                          " --experiments static --seeds 1 --short --no-stills --out " +
                          (d / "out").string() + " > " + (d / "log").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read((d / "log").string());
  EXPECT_TRUE(fs::exists(d / "out" / "index.html"));
  EXPECT_TRUE(is_png(d / "out" / "plots" / "static_angles.png"));
  EXPECT_TRUE(fs::exists(d / "out" / "runs" / "static" / "seed_0" / "metrics.json"));
  EXPECT_FALSE(fs::exists(d / "out" / "runs" / "static" / "seed_1"));
  fs::remove_all(d);
}
