// run_suite: the definition, the chosen experiments and options, the runs (suite_runs.cpp), then
// the tables (tables.cpp) and the report (report.cpp); and the confidence intervals of the
// tables' means.
#include "experiments/suite/suite.hpp"

#include "sim/io/data_dir.hpp"
#include "sim/io/text_io.hpp"

#include "experiments/suite/report.hpp"
#include "experiments/suite/suite_internal.hpp"
#include "experiments/suite/tables.hpp"
#include "firmware/tools/fusion_file.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <thread>

namespace armtwin::experiments::suite {
namespace fs = std::filesystem;

double student_t_975(int dof) {
  if (dof < 1) throw std::invalid_argument("student_t_975: dof must be at least 1");
  // P(|T| < t) for integer dof in closed form (Abramowitz & Stegun 26.7.3, 26.7.4), inverted by
  // bisection: it rises monotonically from 0 at t = 0.
  auto two_sided_mass = [dof](double t) {
    const double theta = std::atan(t / std::sqrt(static_cast<double>(dof)));
    const double c = std::cos(theta), s = std::sin(theta);
    if (dof == 1) return 2.0 * theta / std::numbers::pi;
    double sum = 1.0, term = 1.0;
    for (int k = dof % 2 == 1 ? 2 : 1; k <= dof - 3; k += 2) {
      term *= c * c * k / (k + 1);
      sum += term;
    }
    return dof % 2 == 1 ? 2.0 / std::numbers::pi * (theta + s * c * sum) : s * sum;
  };
  double lo = 0.0, hi = 1000.0;  // t(0.975, 1) = 12.7
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (two_sided_mass(mid) < 0.95 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double ci95_half_width(double std, int n) {
  return n < 2 ? 0.0 : student_t_975(n - 1) * std / std::sqrt(static_cast<double>(n));
}

SuiteResult run_suite(const SuiteOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::string def_path = opt.definition.empty() ? default_suite_path() : opt.definition;
  SuiteDefinition def = load_suite_definition(def_path);
  // The experiments chosen, in the definition's order.
  std::vector<size_t> chosen;
  for (const auto& want : opt.experiments) {
    bool found = false;
    for (size_t i = 0; i < def.experiments.size(); ++i)
      if (def.experiments[i].id == want) found = true;
    if (!found) {
      std::string ids;
      for (const auto& e : def.experiments) ids += (ids.empty() ? "" : ", ") + e.id;
      throw SuiteError("no experiment '" + want + "' in " + def_path + " (it has: " + ids + ")");
    }
  }
  for (size_t i = 0; i < def.experiments.size(); ++i) {
    bool take = opt.experiments.empty();
    for (const auto& want : opt.experiments) take = take || want == def.experiments[i].id;
    if (take) chosen.push_back(i);
  }
  const int seeds = opt.seeds > 0 ? opt.seeds : (opt.short_run ? def.short_seeds : def.seeds);
  // The side-by-side algorithms: the options' (none for {"none"}), else the definition's.
  std::vector<std::string> algorithms = opt.algorithms.empty() ? def.algorithms : opt.algorithms;
  if (algorithms.size() == 1 && algorithms[0] == "none") algorithms.clear();
  if (const std::string why = detail::check_algorithms(algorithms, def.fusion_sets); !why.empty())
    throw SuiteError("--algorithms: " + why);
  const std::string python = opt.plots ? check_python(opt.python) : opt.python;

  if (!opt.fusion_file.empty()) {  // checked before any run (errors name file, line and key)
    fusion::MahonyEkfParams<float> p;
    firmware::tools::read_fusion_file(opt.fusion_file, p);
  }

  SuiteResult res;
  res.out_dir = opt.out_dir;
  sim::io::prepare_output_dir(opt.out_dir);
  if (!opt.fusion_file.empty()) {
    sim::io::copy_file_atomically(opt.fusion_file, opt.out_dir + "/fusion.toml");
    res.notes.push_back("every run's [fusion] is adjusted by " + opt.fusion_file +
                        " (copied to fusion.toml), over its scenario's own keys");
  }
  const std::string revision = opt.revision.empty() ? project_revision() : opt.revision;

  // Runs draw their own bar on a terminal; every other stage reports here.
  Progress progress(opt.progress < 0   ? progress_mode(false)
                    : opt.progress > 0 ? ProgressMode::kBar
                                       : ProgressMode::kOff,
                    "suite");
  if (progress.mode() == ProgressMode::kLines) progress.stage("runs");
  detail::RunPlan plan;
  plan.def = &def;
  plan.chosen = chosen;
  plan.algorithms = algorithms;
  plan.seeds = seeds;
  plan.revision = revision;
  detail::execute_runs(plan, opt, wall0, res);
  res.runs_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  // Tables, plots, stills, report.
  const int n_threads_for_plots = std::max(
      1,
      opt.jobs > 0 ? opt.jobs : std::min(2, static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<ExperimentTables> tabs;
  for (size_t ei : chosen) tabs.push_back(make_tables(def, ei, res.runs, res.notes));
  std::optional<Table> side_by_side;
  std::optional<Table> on_recordings;
  if (!algorithms.empty()) {
    side_by_side = algorithm_table(def, chosen, algorithms, res.algorithm_runs);
    const std::string dir = opt.recordings_dir.empty() ? sim::io::broad_dir() : opt.recordings_dir;
    if (fs::is_directory(dir)) {
      on_recordings = recordings_table(algorithms, dir, def.fusion_sets);
    } else {
      res.notes.push_back("no recordings table: " + dir + " is not a directory of trials");
    }
  }
  ReportInputs ri;
  ri.def = &def;
  ri.algorithms = side_by_side ? &*side_by_side : nullptr;
  ri.recordings = on_recordings ? &*on_recordings : nullptr;
  ri.algorithm_runs = &res.algorithm_runs;
  ri.ekf_sweep = res.ekf_sweep ? &*res.ekf_sweep : nullptr;
  ri.chosen = chosen;
  ri.runs = &res.runs;
  ri.tables = &tabs;
  ri.out_dir = opt.out_dir;
  ri.revision = revision;
  ri.seeds = seeds;
  ri.short_run = opt.short_run;
  ri.python = python;
  if (opt.plots && python != opt.python)
    res.notes.push_back("plotted with " + python + " ('" + opt.python +
                        "' on PATH cannot import matplotlib)");
  ri.plots = opt.plots;
  ri.stills = opt.stills;
  ri.plot_processes = n_threads_for_plots;
  ri.plots_s = &res.plots_s;
  ri.stills_s = &res.stills_s;
  ri.progress = &progress;
  res.summary = write_report(ri, res.notes);
  res.report_html = opt.out_dir + "/index.html";
  res.summary_json = opt.out_dir + "/summary.json";
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace armtwin::experiments::suite
