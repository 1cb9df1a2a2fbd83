// The suite's side-by-side comparison of filters: the [suite] algorithms list and its checks, the
// scenario each algorithm's run gets, and the table of RMS errors per experiment point and
// algorithm, whose cells must be the scores of the same scenarios run one by one.
#include "experiments/recordings/log_run.hpp"
#include "experiments/runner/run_config.hpp"
#include "experiments/runner/runner.hpp"
#include "experiments/suite/suite.hpp"
#include "experiments/suite/tables.hpp"
#include "tests/experiments/suite/suite_test_util.hpp"
#include "tests/support/test_files.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace fs = std::filesystem;
using namespace armtwin::experiments;
using namespace armtwin::experiments::suite;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string read(const fs::path& p) {
  return armtwin::test::read_test_file(p.string());
}

// A fresh directory of this test's own.
fs::path temp_dir(const std::string& name) {
  const fs::path d = armtwin::test::test_dir("suite_algorithms_test") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

const std::string kScenarios = std::string(ARMTWIN_SOURCE_DIR) + "/experiments/scenarios";

// One static experiment of 3 s (short); `suite_extra` goes into [suite].
std::string static_suite(const std::string& suite_extra) {
  return "[suite]\nseeds = 2\nshort_seeds = 2\n" + suite_extra +
         "[[experiment]]\nid = \"static\"\nkind = \"static\"\ntitle = \"Static\"\n"
         "scenario = \"" +
         kScenarios + "/static.toml\"\n[experiment.short]\n\"scenario.duration\" = \"3 s\"\n";
}

// GIVEN a suite file whose [suite] algorithms has an unknown name, or a name twice
// WHEN it is loaded
// THEN the error names the file, the line and the key
TEST(SuiteAlgorithms, GivenABadAlgorithmListWhenLoadedThenTheErrorNamesFileLineAndKey) {
  const fs::path d = temp_dir("bad");
  for (const std::string list : {"[\"vqf\", \"kalman\"]", "[\"vqf\", \"vqf\"]"}) {
    write(d / "bad.toml", static_suite("algorithms = " + list + "\n"));
    try {
      (void)load_suite_definition((d / "bad.toml").string());
      ADD_FAILURE() << "no error for " << list;
    } catch (const std::exception& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.toml:4:"), std::string::npos) << what;
      EXPECT_NE(what.find("suite.algorithms"), std::string::npos) << what;
    }
  }
  write(d / "good.toml", static_suite("algorithms = [\"paper\", \"madgwick\"]\n"));
  EXPECT_EQ(load_suite_definition((d / "good.toml").string()).algorithms,
            (std::vector<std::string>{"paper", "madgwick"}));
}

// GIVEN a suite experiment
// WHEN its scenario is generated for "paper", for "vqf" and for none
// THEN "paper" runs the Mahony-EKF with the paper's parameters and the scenario's own
//      declination; "vqf" runs VQF; none keeps the scenario's (the Mahony-EKF, robust defaults)
TEST(SuiteAlgorithms, GivenAnAlgorithmWhenTheScenarioIsGeneratedThenItsFusionSelectsIt) {
  const fs::path d = temp_dir("gen");
  write(d / "s.toml", static_suite(""));
  const SuiteDefinition def = load_suite_definition((d / "s.toml").string());
  auto config = [&](const std::string& algorithm) {
    const fs::path p =
        d / ("gen_" + (algorithm.empty() ? std::string("own") : algorithm) + ".toml");
    write(p, generate_scenario_text(def, 0, 0, 0, true, algorithm));
    return load_run_config(load_scenario(p.string()));
  };
  const RunConfig own = config("");
  const RunConfig paper = config("paper");
  const RunConfig vqf = config("vqf");
  const auto paper_params = armtwin::fusion::paperMahonyEkfParams<float>();
  for (int n = 0; n < 2; ++n) {
    const auto& fw = paper.system.node[n].firmware;
    EXPECT_EQ(fw.algorithm, armtwin::firmware::node::FusionAlgorithm::kMahonyEkf);
    EXPECT_EQ(fw.fusion.mahony.kp, paper_params.mahony.kp);
    EXPECT_EQ(fw.fusion.ekf_uses_bias_corrected_gyro, paper_params.ekf_uses_bias_corrected_gyro);
    EXPECT_EQ(fw.fusion.mahony.accel_rejection.enabled,
              paper_params.mahony.accel_rejection.enabled);
    EXPECT_EQ(fw.fusion.mahony.declination_rad,
              own.system.node[n].firmware.fusion.mahony.declination_rad);
    EXPECT_EQ(vqf.system.node[n].firmware.algorithm,
              armtwin::firmware::node::FusionAlgorithm::kVqf);
    EXPECT_EQ(own.system.node[n].firmware.algorithm,
              armtwin::firmware::node::FusionAlgorithm::kMahonyEkf);
    EXPECT_NE(own.system.node[n].firmware.fusion.ekf_uses_bias_corrected_gyro,
              paper_params.ekf_uses_bias_corrected_gyro);
  }
  EXPECT_THROW((void)generate_scenario_text(def, 0, 0, 0, true, "kalman"), SuiteError);
}

// GIVEN a short static experiment with two seeds, compared across three algorithms
// WHEN the suite runs
// THEN the side-by-side table has one row per algorithm, in order, whose cells are the mean over
//      the seeds of the same scenario run on its own with that algorithm; the mahony_ekf row
//      equals the suite's own runs; the table is written as CSV and Markdown, into summary.json
//      and index.html; without algorithms no comparison is run
TEST(SuiteAlgorithms, GivenThreeAlgorithmsWhenTheSuiteRunsThenTheTableHoldsTheirSingleRunScores) {
  const fs::path d = temp_dir("e2e");
  write(d / "s.toml", static_suite(""));
  SuiteOptions o = short_run_options(d / "s.toml", d / "out");
  o.algorithms = {"vqf", "mahony_ekf", "paper"};
  const SuiteResult r = run_suite(o);
  ASSERT_EQ(r.runs.size(), 2u);
  ASSERT_EQ(r.algorithm_runs.size(), 6u);
  const fs::path out = o.out_dir;
  EXPECT_TRUE(fs::exists(out / "tables" / "algorithms.csv"));
  EXPECT_TRUE(fs::exists(out / "tables" / "algorithms.md"));
  EXPECT_NE(read(out / "index.html").find("id=\"algorithms\""), std::string::npos);
  const auto summary = nlohmann::json::parse(read(out / "summary.json"));
  ASSERT_TRUE(summary.contains("algorithms"));
  EXPECT_EQ(summary["algorithms"]["runs"].size(), 6u);
  const auto& table = summary["algorithms"]["table"];
  ASSERT_EQ(table["rows"].size(), 3u);
  ASSERT_EQ(table["columns"].size(), 9u);

  const SuiteDefinition def = load_suite_definition(o.definition);
  for (size_t k = 0; k < o.algorithms.size(); ++k) {
    const auto& row = table["rows"][k];
    EXPECT_EQ(row[2], o.algorithms[k]);
    // The same scenarios, run one by one.
    std::array<std::array<double, 3>, 2> sum{};
    for (int s = 0; s < 2; ++s) {
      const fs::path p = d / ("single_" + o.algorithms[k] + std::to_string(s) + ".toml");
      write(p, generate_scenario_text(def, 0, 0, s, true, o.algorithms[k]));
      const Scenario sc = load_scenario(p.string());
      const RunResult single = run_scenario(sc, load_run_config(sc), RunOutputs{});
      for (int n = 0; n < 2; ++n) {
        const NodeScore& a = single.node[n][kAfter];
        sum[n][0] += a.total.rms() * kRadToDeg / 2;
        sum[n][1] += a.heading.rms() * kRadToDeg / 2;
        sum[n][2] += a.inclination.rms() * kRadToDeg / 2;
      }
    }
    for (int n = 0; n < 2; ++n)
      for (int c = 0; c < 3; ++c) {
        const auto& cell = row[3 + 3 * n + c];
        EXPECT_EQ(cell["n"], 2);
        EXPECT_NEAR(cell["mean"].get<double>(), sum[n][c], 1e-12) << o.algorithms[k] << n << c;
      }
    if (o.algorithms[k] == "mahony_ekf")
      for (int n = 0; n < 2; ++n) {
        const double own = (r.runs[0].result.node[n][kAfter].total.rms() +
                            r.runs[1].result.node[n][kAfter].total.rms()) *
                           kRadToDeg / 2;
        EXPECT_NEAR(row[3 + 3 * n]["mean"].get<double>(), own, 1e-12);
      }
  }
  // The filters differ, so the rows do.
  EXPECT_NE(table["rows"][0][3]["mean"], table["rows"][1][3]["mean"]);

  o.algorithms = {"none"};
  o.out_dir = (d / "out_none").string();
  const SuiteResult plain = run_suite(o);
  EXPECT_TRUE(plain.algorithm_runs.empty());
  EXPECT_FALSE(
      nlohmann::json::parse(read(fs::path(o.out_dir) / "summary.json")).contains("algorithms"));
  EXPECT_FALSE(fs::exists(fs::path(o.out_dir) / "algorithms"));
}

// GIVEN a folder holding one shipped trial
// WHEN the recordings table is made for the Mahony-EKF, the paper's algorithm and VQF
// THEN each cell is armtwin log's own figure for that filter (score_log, score_log_estimate)
//      and the mean row of one trial is that trial's row
TEST(SuiteRecordings, GivenATrialWhenTabulatedThenEachCellIsArmtwinLogsFigure) {
  const fs::path dir = temp_dir("trials");
  const std::string trial =
      std::string(ARMTWIN_BINARY_DIR) + "/data/broad/24_disturbed_tapping_A.csv";
  std::filesystem::copy_file(trial, dir / "24_disturbed_tapping_A.csv");
  const Table t = recordings_table({"mahony_ekf", "paper", "vqf"}, dir.string());
  ASSERT_EQ(t.rows.size(), 2u);
  ASSERT_EQ(t.columns.size(), 1u + 3u * 3u);
  const ImuLog log = read_trial(trial);
  LogFilter vqf;
  vqf.algorithm = armtwin::fusion::Algorithm::kVqf;
  const double expected[3] = {
      score_log(log, LogFusionParams{}).after.total_deg,
      score_log(log, armtwin::fusion::paperMahonyEkfParams<armtwin::fusion::Scalar>()).after.total_deg,
      score_log_estimate(log, vqf).total_deg};
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(t.rows[0][1 + 3 * a].mean, expected[a]) << t.columns[1 + 3 * a];
    EXPECT_DOUBLE_EQ(t.rows[1][1 + 3 * a].mean, expected[a]) << "mean row";
  }
}

}  // namespace
