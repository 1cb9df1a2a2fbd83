// The experiment suite: the paper's experiments (static test, stepper rig, elbow bending,
// goniometer trials, arm tracking) as generated scenario runs, Monte Carlo over seeds, each run in
// its own directory, then tables in the paper's layout with the paper's values beside ours, PNG
// plots (python3 + matplotlib, experiments/report/plots.py), stills (sim/render) and an HTML
// report tying them together. The definition file: experiments/suite/suite.toml; docs/suite.md.
#pragma once

#include "experiments/runner/runner.hpp"
#include "experiments/scenario/scenario.hpp"
#include "experiments/suite/ekf_sweep.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace armtwin::experiments::suite {

class SuiteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Kind { kStatic, kRig, kElbow, kGoniometer, kTracking };

// One node's reading at a goniometer point: the set angle and the paper's measured values.
struct GonioRead {
  bool used = false;
  double set_deg = 0.0;
  double paper_before_deg = 0.0, paper_after_deg = 0.0;
};

// A point of an experiment: one scenario (before the seeds vary).
struct Point {
  std::string label;
  std::string scenario;           // base scenario file (resolved); empty: the experiment's
  toml::table set;                // dotted-path overrides
  std::array<GonioRead, 2> read;  // [node], goniometer experiments only
};

struct Experiment {
  std::string id, title;
  Kind kind = Kind::kStatic;
  std::string scenario;  // resolved path
  toml::table set, short_set;
  std::vector<Point> points;  // at least one
  int angle = -1;             // goniometer: Euler angle read (0 roll, 1 pitch, 2 yaw)
  double sign = 1.0;          // goniometer: paper value = sign * our Euler angle
  bool compare = true;        // false: left out of the side-by-side algorithms
  bool series_every_point = true;  // time-series plots of every point; false: the first only
  // elbow: the paper's value per point, [node][angle] ("forearm.pitch" = [...]).
  std::array<std::array<std::vector<double>, 3>, 2> paper;
};

// The filters a side-by-side comparison can run: the [fusion] algorithm names, and "paper", the
// Mahony-EKF with preset = "paper" (fusion::paperMahonyEkfParams, keeping the scenario's
// declination and magnetometer switch).
inline const std::vector<std::string>& comparable_algorithms() {
  static const std::vector<std::string> names = {"mahony_ekf", "paper", "mahony", "madgwick",
                                                 "vqf"};
  return names;
}

// [suite.ekf_sweep]: the runs of one rig experiment (its runs as defined) replayed over a grid of
// the EKF's R and Q (experiments/suite/ekf_sweep.hpp).
struct EkfSweepDefinition {
  std::string experiment;  // id of a rig experiment
  EkfSweepParams params;   // r0 and q grids (jobs and settle band are the suite's)
};

struct SuiteDefinition {
  std::string path;
  int seeds = 5, short_seeds = 2;
  double still_time_s = -1.0;  // < 0: the end of the run
  // [suite] algorithms: each chosen experiment's scenarios run again once per name (see
  // comparable_algorithms) for the side-by-side table; empty: no comparison.
  std::vector<std::string> algorithms;
  // [suite] fusion_sets = { name = "file.toml" }: a name usable in `algorithms` that runs the
  // Mahony-EKF with that [fusion] file over the scenario's own keys (resolved path).
  std::map<std::string, std::string> fusion_sets;
  std::optional<EkfSweepDefinition> ekf_sweep;
  std::vector<Experiment> experiments;
};

// Reads a suite definition; errors name the file, line and key.
SuiteDefinition load_suite_definition(const std::string& path);
// experiments/suite/suite.toml under the working directory if it exists, else under the source
// tree.
std::string default_suite_path();

struct SuiteOptions {
  std::string definition;                // empty: default_suite_path()
  std::vector<std::string> experiments;  // ids to run; empty: all
  int seeds = 0;                         // Monte Carlo draws per run; 0: the definition's
  bool short_run = false;                // the quick configuration
  std::string out_dir = "out/suite";
  int jobs = 0;        // parallel runs; 0: min(2, hardware threads)
  int progress = -1;   // progress bar on stderr: 1 on, 0 off, -1 when stderr is a tty
  bool plots = true;   // PNG plots through python3 (required when on)
  bool stills = true;  // one render per experiment (sim/render)
  std::string python = "python3";
  std::string revision;  // empty: project_revision()
  // Side by side: these algorithms instead of the definition's [suite] algorithms (empty: the
  // definition's; {"none"}: no comparison).
  std::vector<std::string> algorithms;
  // Recorded trials the side-by-side algorithms also run on (BROAD CSV or MAT files with a
  // reference), a table of the report; empty: the shipped trials of the build.
  std::string recordings_dir;
  // A [fusion] file (the format of `armtwin gates --fusion`) applied to every run over its
  // scenario's own [fusion] keys; empty: none.
  std::string fusion_file;
  // Runs whose scenarios differ only after the truth (seed of the chips, wear, disturbances,
  // fusion) replay one recorded truth (truth_key); false: every run generates its own. The
  // results are the same either way.
  bool share_truth = true;
};

// One generated run and its scores.
struct SuiteRun {
  size_t experiment = 0, point = 0;
  std::string algorithm;  // a comparison run's algorithm; empty: the scenario's own (the paper's
                          // tables)
  int seed_index = 0;
  uint64_t seed = 0;
  std::string dir;  // relative to the output directory
  RunResult result;
  // Mean true Euler angles in the scoring window (circular mean), [node][angle] in rad.
  std::array<std::array<double, 3>, 2> truth_mean_rad{};
};

struct SuiteResult {
  std::string out_dir;
  std::string report_html;                // <out>/index.html
  std::string summary_json;               // <out>/summary.json
  std::vector<SuiteRun> runs;            // the scenarios as defined (the paper's tables)
  std::vector<SuiteRun> algorithm_runs;  // the side-by-side runs, one set per algorithm
  std::optional<EkfSweepResult> ekf_sweep;  // [suite.ekf_sweep], when its experiment ran
  size_t runs_executed = 0;  // scenarios run (a "mahony_ekf" set served by the runs as defined
                             // is not run again)
  size_t truths_generated = 0;  // physics truths computed for them (one per truth_key)
  nlohmann::json summary;                 // what summary.json holds (no wall times: deterministic)
  std::vector<std::string> notes;         // gaps and warnings, also in the report
  double wall_s = 0.0;                    // the whole suite
  double runs_s = 0.0, plots_s = 0.0, stills_s = 0.0;  // its stages
};

// Runs the suite: throws SuiteError on bad definitions, on a missing python3/matplotlib (with
// plots on) and when a run fails.
SuiteResult run_suite(const SuiteOptions& options);

// The 97.5 % quantile of Student's t distribution with `dof` (>= 1) degrees of freedom.
double student_t_975(int dof);
// Half the width of the 95 % confidence interval of a mean over n draws with sample standard
// deviation `std`: t(0.975, n - 1) * std / sqrt(n); 0 for n < 2.
double ci95_half_width(double std, int n);

// The scenario TOML text of one run (base file + overrides + seed), as written into its
// directory; a non-empty `algorithm` (one of comparable_algorithms()) then sets [fusion]
// algorithm (and preset = "paper" for "paper"). Exposed for tests.
std::string generate_scenario_text(const SuiteDefinition& def, size_t experiment, size_t point,
                                   int seed_index, bool short_run,
                                   const std::string& algorithm = "");

}  // namespace armtwin::experiments::suite
