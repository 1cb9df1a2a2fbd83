// The suite's artefacts after the runs: tables (Markdown, CSV), summary.json, PNG plots through
// python3 + matplotlib (experiments/report/plots.py), one still per experiment (sim/render) and
// index.html tying them together.
#pragma once

#include "experiments/runner/progress.hpp"
#include "experiments/suite/suite.hpp"
#include "experiments/suite/tables.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace armtwin::experiments::suite {

// The interpreter to plot with: `python` if it runs and imports matplotlib, else (for the default
// "python3") Debian's /usr/bin/python3 if that does. Throws SuiteError when neither can plot.
std::string check_python(const std::string& python);

// experiments/report/plots.py under the working directory, else under the source tree.
std::string plots_script_path();

struct ReportInputs {
  const SuiteDefinition* def = nullptr;
  std::vector<size_t> chosen;  // experiment indices, in order
  const std::vector<SuiteRun>* runs = nullptr;
  const std::vector<ExperimentTables>* tables = nullptr;  // one per chosen experiment
  const Table* algorithms = nullptr;  // the side-by-side table (algorithm_table), if any
  const Table* recordings = nullptr;  // the same algorithms on recordings (recordings_table)
  const std::vector<SuiteRun>* algorithm_runs = nullptr;  // its runs
  const EkfSweepResult* ekf_sweep = nullptr;  // [suite.ekf_sweep], if it ran
  std::string out_dir, revision, python;
  int seeds = 1;
  int plot_processes = 2;      // python processes drawing in parallel
  double* plots_s = nullptr;   // out: wall time of the plots [s] (if set)
  double* stills_s = nullptr;  // out: wall time of the stills [s] (if set)
  Progress* progress = nullptr;  // the "plots and stills" stage: one step per still and plotter
  bool short_run = false, plots = true, stills = true;
};

// Writes tables/, plots/, stills/, summary.json and index.html; returns the summary JSON.
// Gaps (no renderer, a failed still) are appended to `notes`.
nlohmann::json write_report(const ReportInputs& in, std::vector<std::string>& notes);

// One PNG of a finished run at time t_s (< 0: its end): the true pose with the estimate (after
// correction) as a ghost. Returns false with `why` when no renderer is built in or it fails.
bool render_run_still(const std::string& run_dir, double t_s, const std::string& png_path,
                      std::string& why);

}  // namespace armtwin::experiments::suite
