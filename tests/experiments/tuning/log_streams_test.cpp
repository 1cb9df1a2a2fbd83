// Tuning on recorded logs: [[train]] / [[held_out]] entries that name a log or a shipped BROAD
// trial, their errors (file, line, key), and a tune whose log scores are score_log's, the code
// `armtwin log` runs, computed here directly from the written best.toml.
#include "experiments/tuning/log_streams.hpp"
#include "experiments/tuning/tune_job.hpp"
#include "tests/support/test_files.hpp"
#include "tests/support/thrown.hpp"

#include "experiments/recordings/log_run.hpp"
#include "experiments/scenario/scenario.hpp"
#include "firmware/tools/fusion_file.hpp"
#include "tuning_test_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace armtwin::experiments::tuning {

using ::armtwin::test::read_test_file;
using firmware::tools::read_filter_file;
using firmware::tools::read_fusion_file;
namespace {

std::string dir() {
  return ::armtwin::test::test_dir("log_streams_test").string();
}

std::string write(const std::string& name, const std::string& text) {
  return ::armtwin::test::write_test_file("log_streams_test", name, text);
}

// The header and the first `rows` rows of shipped trial 02 (its reference and movement flag
// start near row 11,450, so 14,000 rows hold about 2,500 scored samples) as `name` in dir().
std::string cut_of_trial_02(const std::string& name, int rows) {
  std::ifstream in(find_trial("02"));
  std::string text, line;
  for (int i = 0; i <= rows && std::getline(in, line); ++i) text += line + "\n";
  return write(name, text);
}

// The definition's error, or a failure if it loads.
ScenarioError load_error(const std::string& def) {
  return ::armtwin::test::config_error_of([&] { load_tune_definition(def); }, def);
}

// A definition with one [[param]] on lines 1-4 and `entry` from line 5 on.
std::string definition_with(const std::string& entry) {
  return write("def.toml", "[[param]]\nkey = \"kp\"\nmin = 0.1\nmax = 5.0\n" + entry);
}

TuneOptions quiet_options() {
  TuneOptions o;
  o.out_dir = dir() + "/out";
  o.plot = false;
  o.quiet = true;
  o.jobs = 2;
  return o;
}

struct CutTune {
  std::string train_log;
  std::string held_log;
  TuneResult rep;
};

// A tune of `tables` ([tune], [search], [[param]]) trained on the first 14,000 rows of trial 02,
// the first 13,000 held out.
CutTune tune_on_cuts_of_trial_02(const std::string& tables) {
  CutTune t;
  t.train_log = cut_of_trial_02("train_cut.csv", 14000);
  t.held_log = cut_of_trial_02("held_cut.csv", 13000);
  const std::string def =
      write("def.toml",
            tables + "[[train]]\nlog = \"train_cut.csv\"\n[[held_out]]\nlog = \"held_cut.csv\"\n");
  t.rep = run_tune(load_tune_definition(def), quiet_options());
  return t;
}

// Objective of one log as the tuner's rule states it, from score_log's own outputs.
double objective_of(const ImuLog& log, const LogFusionParams& p, const ObjectiveSpec& o) {
  LogTrace trace;
  const LogScore s = score_log(log, p, &trace);
  const RmsSplit& r = o.method == kAfter ? s.after : s.before;
  double worst = 0.0;
  for (const auto& e : o.method == kAfter ? trace.err_after : trace.err_before)
    worst = std::max(worst, e.total_deg);
  return o.w_total_rms * r.total_deg + o.w_heading_rms * r.heading_deg +
         o.w_inclination_rms * r.inclination_deg + o.w_worst * worst;
}

// GIVEN a definition with a log (relative path, format file, weight) and a shipped trial
// WHEN it is loaded
// THEN the log's path is resolved next to the definition, the trial to the build's extracted
//      file, weights default to 1, and each is named by its file's stem
TEST(TuneLogDefinition, GivenLogAndTrialEntries_WhenLoaded_ThenPathsWeightsAndNamesResolve) {
  write("cut.csv", "t_s\n");
  write("fmt.toml", "");
  const std::string def = definition_with(
      "[[train]]\nlog = \"cut.csv\"\nformat = \"fmt.toml\"\nweight = 2.5\n"
      "[[held_out]]\ntrial = \"06\"\n");
  const TuneDefinition d = load_tune_definition(def);
  ASSERT_EQ(d.train_logs.size(), 1u);
  ASSERT_EQ(d.held_out_logs.size(), 1u);
  EXPECT_TRUE(d.train.empty());
  EXPECT_TRUE(std::filesystem::equivalent(d.train_logs[0].path, dir() + "/cut.csv"));
  EXPECT_TRUE(std::filesystem::equivalent(d.train_logs[0].format_path, dir() + "/fmt.toml"));
  EXPECT_EQ(d.train_logs[0].weight, 2.5);
  EXPECT_EQ(d.train_logs[0].name, "cut");
  EXPECT_TRUE(std::filesystem::equivalent(
      d.held_out_logs[0].path, shipped_broad_dir() + "/06_undisturbed_fast_rotation_A.csv"));
  EXPECT_TRUE(d.held_out_logs[0].format_path.empty());
  EXPECT_EQ(d.held_out_logs[0].weight, 1.0);
  EXPECT_EQ(d.held_out_logs[0].name, "06_undisturbed_fast_rotation_A");
}

struct BadEntry {
  const char* entry;  // from line 5 of the definition
  const char* key;
  int line;
};

class TuneLogDefinitionError : public ::testing::TestWithParam<BadEntry> {};

// GIVEN a log entry with an unknown key, a missing file, a scenario as well, a bad weight, an
//       unknown trial, or a format for a shipped trial
// WHEN the definition is loaded
// THEN a ScenarioError names the definition, the offending key and its line
TEST_P(TuneLogDefinitionError, GivenBadLogEntry_WhenLoaded_ThenErrorNamesFileLineAndKey) {
  write("cut.csv", "t_s\n");
  write("sc.toml", "");
  const std::string def = definition_with(GetParam().entry);
  const ScenarioError e = load_error(def);
  EXPECT_EQ(e.file(), def);
  EXPECT_EQ(e.key(), GetParam().key) << e.what();
  EXPECT_EQ(e.line(), GetParam().line) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Entries, TuneLogDefinitionError,
    ::testing::Values(
        BadEntry{"[[train]]\nlog = \"cut.csv\"\ncolour = 1\n", "train[0].colour", 7},
        BadEntry{"[[train]]\nlog = \"missing.csv\"\n", "train[0].log", 6},
        BadEntry{"[[train]]\nscenario = \"sc.toml\"\nlog = \"cut.csv\"\n", "train[0].log", 7},
        BadEntry{"[[train]]\nlog = \"cut.csv\"\n[[held_out]]\nlog = \"cut.csv\"\n"
                 "weight = 0\n",
                 "held_out[0].weight", 9},
        BadEntry{"[[train]]\ntrial = \"99\"\n", "train[0].trial", 6},
        BadEntry{"[[train]]\ntrial = \"02\"\nformat = \"cut.csv\"\n", "train[0].format", 7},
        BadEntry{"[[train]]\nlog = \"cut.csv\"\nformat = \"nope.toml\"\n", "train[0].format", 7}));

// GIVEN a directory with trials a_1.csv and a_2.csv
// WHEN trials are looked up by a prefix both share, by an exact stem, and by a missing name
// THEN the shared prefix and the missing name are errors, the exact stem finds its file
TEST(TuneLogTrial, GivenTwoTrialsSharingPrefix_WhenLookedUp_ThenOnlyUniqueMatchesResolve) {
  write("a_1.csv", "t_s\n");
  write("a_2.csv", "t_s\n");
  EXPECT_THROW(find_trial("a", dir()), std::invalid_argument);
  EXPECT_THROW(find_trial("b", dir()), std::invalid_argument);
  EXPECT_TRUE(std::filesystem::equivalent(find_trial("a_2", dir()), dir() + "/a_2.csv"));
}

// GIVEN a 40 s log
// WHEN it is fitted to 25 s and to 100 s
// THEN the first keeps the rows of its first 25 s, the second repeats the log with times running
//      on (each copy one log span plus one step later) and lasts at most 100 s
TEST(TuneLogTrial, GivenLog_WhenFittedToDuration_ThenCutOrRepeatedWithIncreasingTimes) {
  ImuLog log;
  for (int i = 0; i <= 400; ++i) {
    ImuLogSample s;
    s.t_s = 5.0 + 0.1 * i;
    s.omega_S.x() = i;
    log.rows.push_back(s);
  }
  const ImuLog cut = fit_log_duration(log, 25.0);
  ASSERT_EQ(cut.rows.size(), 251u);
  EXPECT_DOUBLE_EQ(cut.rows.back().t_s, 30.0);
  const ImuLog rep = fit_log_duration(log, 100.0);
  // Copies start at 5, 45.1, 85.2: 401 + 401 + the rows of 85.2 .. 105.0 (199).
  ASSERT_EQ(rep.rows.size(), 401u + 401u + 199u);
  EXPECT_NEAR(rep.rows[401].t_s, 45.1, 1e-9);
  EXPECT_EQ(rep.rows[401].omega_S.x(), 0.0);
  for (size_t k = 1; k < rep.rows.size(); ++k) ASSERT_GT(rep.rows[k].t_s, rep.rows[k - 1].t_s);
  EXPECT_LE(rep.rows.back().t_s - 5.0, 100.0);
}

// GIVEN a tune of kp and ekf_r0 on a cut of trial 02, a shorter cut held out
// WHEN it runs
// THEN its best is no worse than the defaults; the log's best objective is score_log's total RMS
//      after the EKF with best.toml read as `armtwin log --fusion best.toml` reads it, bit for
//      bit; the held-out log is reported (scores.csv row by its stem, default score_log's with
//      the defaults) and best.toml's comment carries both sets' values
TEST(TuneLogJob, GivenCutTrial_WhenTuned_ThenScoresAreScoreLogsAndHeldOutIsReported) {
  const auto [train_log, held_log, rep] = tune_on_cuts_of_trial_02(R"(
[tune]
sensitivity_points = 3
[search]
grid = 3
max_evals = 16
[[param]]
key = "kp"
min = 0.05
max = 5.0
log = true
[[param]]
key = "ekf_r0"
min = 1e-6
max = 1e-1
log = true
)");
  EXPECT_LE(rep.train_best, rep.train_default);

  LogFusionParams from_file{};
  read_fusion_file(rep.best_file, from_file);
  const ImuLog train = read_trial(train_log);
  const ImuLog held = read_trial(held_log);
  EXPECT_EQ(rep.train_best, score_log(train, from_file).after.total_deg);
  EXPECT_EQ(rep.train_default, score_log(train, LogFusionParams{}).after.total_deg);
  const double held_default = score_log(held, LogFusionParams{}).after.total_deg;
  const double held_best = score_log(held, from_file).after.total_deg;
  EXPECT_EQ(rep.held_out_default, held_default);
  EXPECT_EQ(rep.held_out_best, held_best);

  ASSERT_EQ(rep.entries.size(), 2u);
  EXPECT_EQ(rep.entries[1].set, "held_out");
  EXPECT_EQ(rep.entries[1].name, "held_cut");
  EXPECT_EQ(rep.entries[1].objective_default, held_default);
  EXPECT_EQ(rep.entries[1].objective_best, held_best);
  const std::string scores = read_test_file(dir() + "/out/scores.csv");
  char row[160];
  std::snprintf(row, sizeof row, "held_out,held_cut,,%.9g,%.9g\n", held_default, held_best);
  EXPECT_NE(scores.find(row), std::string::npos) << scores;
  std::snprintf(row, sizeof row, "held-out %.9g (defaults %.9g)", held_best, held_default);
  EXPECT_NE(read_test_file(rep.best_file).find(row), std::string::npos)
      << read_test_file(rep.best_file);
}

// GIVEN a definition tuning VQF's time constants on a cut of trial 02, one held out
// WHEN tuned
// THEN best.toml chooses VQF with the best values, and armtwin log's own scoring of VQF with that
//      file (read_filter_file, score_log_estimate) gives the reported figures bit for bit
TEST(TuneLogJob, GivenVqfOnACutTrial_WhenTuned_ThenBestTomlReproducesTheFiguresWithVqf) {
  const auto [train_log, held_log, rep] = tune_on_cuts_of_trial_02(R"(
[tune]
algorithm = "vqf"
sensitivity_points = 3
[search]
grid = 3
max_evals = 10
[[param]]
key = "vqf_tau_acc"
min = 0.5
max = 10.0
log = true
[[param]]
key = "vqf_tau_mag"
min = 2.0
max = 40.0
log = true
)");
  EXPECT_LE(rep.train_best, rep.train_default);
  LogFilter from_file{};
  read_filter_file(rep.best_file, from_file);
  EXPECT_EQ(from_file.algorithm, fusion::Algorithm::kVqf);
  EXPECT_NE(from_file.vqf.tau_acc_s, LogFilter{}.vqf.tau_acc_s);
  LogFilter defaults{};
  defaults.algorithm = fusion::Algorithm::kVqf;
  EXPECT_EQ(rep.train_best, score_log_estimate(read_trial(train_log), from_file).total_deg);
  EXPECT_EQ(rep.train_default, score_log_estimate(read_trial(train_log), defaults).total_deg);
  EXPECT_EQ(rep.held_out_best, score_log_estimate(read_trial(held_log), from_file).total_deg);
}

// GIVEN a definition for Madgwick with a Mahony key, and one for VQF with a simulated scenario
// WHEN loaded
// THEN each is refused naming the key: the filter's own keys only, and logs only
TEST(TuneLogDefinition, GivenAnInfiniteBound_WhenLoaded_ThenErrorNamesTheKeyAndLine) {
  write("cut.csv", "t_s\n");
  const ScenarioError e = load_error(
      write("def.toml", "[[param]]\nkey = \"kp\"\nmin = 0.1\nmax = inf\n[[train]]\nlog = \"cut.csv\"\n"));
  EXPECT_EQ(e.key(), "param[0].max") << e.what();
  EXPECT_EQ(e.line(), 4) << e.what();
}

TEST(TuneLogDefinition, GivenAnotherFilter_WhenItsKeysOrStreamsDoNotFit_ThenErrorNamesTheKey) {
  write("cut.csv", "t_s\n");
  write("sc.toml", "");
  const ScenarioError wrong_key = load_error(write(
      "def.toml", "[tune]\nalgorithm = \"madgwick\"\n[[param]]\nkey = \"kp\"\nmin = 0.1\n"
                  "max = 5.0\n[[train]]\nlog = \"cut.csv\"\n"));
  EXPECT_EQ(wrong_key.key(), "param[0].key") << wrong_key.what();
  EXPECT_EQ(wrong_key.line(), 4) << wrong_key.what();
  const ScenarioError other_filters_key = load_error(write(
      "def3.toml", "[tune]\nalgorithm = \"madgwick\"\n[[param]]\nkey = \"vqf_tau_acc\"\n"
                   "min = 0.5\nmax = 5.0\n[[train]]\nlog = \"cut.csv\"\n"));
  EXPECT_EQ(other_filters_key.key(), "param[0].key") << other_filters_key.what();
  EXPECT_THAT(other_filters_key.what(), ::testing::HasSubstr("madgwick_beta"));
  EXPECT_THAT(other_filters_key.what(), ::testing::Not(::testing::HasSubstr("vqf_tau_acc,")));
  const ScenarioError simulated = load_error(write(
      "def2.toml", "[tune]\nalgorithm = \"vqf\"\n[[param]]\nkey = \"vqf_tau_acc\"\nmin = 0.5\n"
                   "max = 5.0\n[[train]]\nscenario = \"sc.toml\"\n"));
  EXPECT_EQ(simulated.key(), "tune.algorithm") << simulated.what();
  EXPECT_EQ(simulated.line(), 2) << simulated.what();
}

// GIVEN two training logs weighted 1 and 3, an objective of total, heading and worst errors
//       before the EKF (Mahony alone)
// WHEN the defaults and the best are scored
// THEN each is the weighted mean of the logs' objectives computed from score_log's before
//      figures and its trace's largest total error
TEST(TuneLogJob, GivenWeightedLogsAndMixedObjective_WhenTuned_ThenWeightedMeanOfScoreLog) {
  const std::string a = cut_of_trial_02("a.csv", 14000);
  const std::string b = cut_of_trial_02("b.csv", 12500);
  const std::string def = write("def.toml", R"(
[tune]
sensitivity_points = 3
[objective]
method = "before"
total_rms = 1.0
heading_rms = 0.5
worst = 0.1
[search]
grid = 3
max_evals = 8
[[param]]
key = "ki"
min = 0.0
max = 0.3
[[train]]
log = "a.csv"
[[train]]
log = "b.csv"
weight = 3
)");
  const TuneDefinition d = load_tune_definition(def);
  const TuneResult rep = run_tune(d, quiet_options());
  const ImuLog la = read_trial(a), lb = read_trial(b);
  const auto mean = [&](const LogFusionParams& p) {
    return (objective_of(la, p, d.objective) + 3.0 * objective_of(lb, p, d.objective)) / 4.0;
  };
  LogFusionParams best{};
  best.mahony.ki = static_cast<float>(rep.best_values[0]);
  EXPECT_NEAR(rep.train_default, mean(LogFusionParams{}), 1e-12 * rep.train_default);
  EXPECT_NEAR(rep.train_best, mean(best), 1e-12 * rep.train_best);
  EXPECT_LE(rep.train_best, rep.train_default);
  EXPECT_TRUE(std::isnan(rep.held_out_default));
}

// GIVEN a training set of a simulated scenario stream and a log of weight 2
// WHEN its defaults are scored, and the scenario's alone in a second tune on the same stream
// THEN the mixed objective is (scenario's + 2 x log's) / 3, the log's from score_log
TEST(TuneLogJob, GivenScenarioAndWeightedLog_WhenTuned_ThenObjectiveIsTheirWeightedMean) {
  const std::string sc = write("short_elbow.toml", testing::short_elbow_scenario(3));
  const std::string log = cut_of_trial_02("cut.csv", 13000);
  const std::string head = R"(
[tune]
sensitivity_points = 3
[search]
grid = 2
max_evals = 4
[[param]]
key = "kp"
min = 0.1
max = 5.0
log = true
[[train]]
scenario = "short_elbow.toml"
)";
  const std::string mixed =
      write("mixed.toml", head + "[[train]]\nlog = \"cut.csv\"\nweight = 2\n");
  const std::string alone = write("alone.toml", head);
  TuneOptions o = quiet_options();
  o.stream_dir = dir() + "/streams";
  o.out_dir = dir() + "/mixed";
  const TuneResult rm = run_tune(load_tune_definition(mixed), o);
  o.out_dir = dir() + "/alone";
  const TuneResult ra = run_tune(load_tune_definition(alone), o);
  const double c_log = score_log(read_trial(log), LogFusionParams{}).after.total_deg;
  EXPECT_NEAR(rm.train_default, (ra.train_default + 2.0 * c_log) / 3.0, 1e-12 * rm.train_default);
  ASSERT_EQ(rm.entries.size(), 2u);
  EXPECT_EQ(rm.entries[0].name, "short_elbow");
  EXPECT_EQ(rm.entries[0].seed, "3");
  EXPECT_EQ(rm.entries[1].name, "cut");
  EXPECT_EQ(rm.entries[1].objective_default, c_log);
}

}  // namespace
}  // namespace armtwin::experiments::tuning
