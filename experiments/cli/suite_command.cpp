#include "experiments/cli/suite_command.hpp"

#include "experiments/cli/common_options.hpp"
#include "experiments/scenario/scenario.hpp"

#include <cstdio>
#include <memory>

namespace armtwin::experiments::cli {

int run_suite_and_print(const suite::SuiteOptions& options, const SuitePrintOptions& print) {
  try {
    suite::SuiteOptions o = options;
    if (print.quiet) o.progress = 0;
    const suite::SuiteResult r = suite::run_suite(o);
    write_json_file(print.json, r.summary.dump(2));
    if (print.quiet) {
      std::printf("%s\n", r.report_html.c_str());
      return 0;
    }
    std::printf(
        "suite: %zu runs on %zu truths, %.1f s (runs %.1f s, plots %.1f s, stills %.1f s)\n",
        r.runs_executed, r.truths_generated, r.wall_s, r.runs_s, r.plots_s, r.stills_s);
    for (const auto& n : r.notes) std::printf("  note: %s\n", n.c_str());
    std::printf("wrote %s (tables: %s/tables/tables.md, figures: %s)\n", r.report_html.c_str(),
                r.out_dir.c_str(), r.summary_json.c_str());
    return 0;
  } catch (const ScenarioError& e) {  // a bad scenario or [fusion] file: the input's error
    std::fprintf(stderr, "armtwin suite: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armtwin suite: %s\n", e.what());
    return 1;
  }
}

void register_suite_command(CLI::App& app, AddAction add) {
  auto o = std::make_shared<suite::SuiteOptions>();
  auto print = std::make_shared<SuitePrintOptions>();
  auto* sub = app.add_subcommand(
      "suite",
      "Run the paper's experiments (static test, stepper rig, elbow bending, goniometer trials, "
      "arm tracking) over Monte Carlo seeds; write per-run directories, the paper's tables with "
      "its values beside ours, PNG plots and an HTML report (<out>/index.html).");
  sub->add_option("--experiments", o->experiments,
                  "Comma-separated experiment ids (default: all of the suite file)")
      ->delimiter(',');
  sub->add_option("--algorithms", o->algorithms,
                  "Also run the chosen experiments with each of these filters and tabulate them "
                  "side by side: comma-separated mahony_ekf, paper, mahony, madgwick, vqf "
                  "(default: the suite file's [suite] algorithms; none: no comparison)")
      ->delimiter(',');
  sub->add_option("--seeds", o->seeds, "Monte Carlo draws per run (default: the suite file's)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--short", o->short_run, "The quick configuration (shorter runs, fewer seeds)");
  add_out_option(sub, o->out_dir, "Output directory")->capture_default_str();
  add_quiet_flag(sub, print->quiet, "No progress; print only the report's path");
  add_json_option(sub, print->json, "Also write the suite's summary (summary.json's content) here");
  sub->add_option("-j,--jobs", o->jobs, "Runs in parallel (default: min(2, cores))")
      ->check(CLI::PositiveNumber);
  sub->add_option("--suite", o->definition,
                  "Suite definition (default: experiments/suite/suite.toml)")
      ->check(CLI::ExistingFile);
  sub->add_option("--fusion", o->fusion_file,
                  "A [fusion] TOML file (e.g. armtwin tune's best.toml) applied to every run over "
                  "its scenario's own [fusion] keys")
      ->check(CLI::ExistingFile);
  sub->add_flag(
      "--no-shared-truth", [o](int64_t) { o->share_truth = false; },
      "Every run generates its own physics truth (slower; the results are the same)");
  sub->add_flag(
      "--no-plots", [o](int64_t) { o->plots = false; }, "Skip the PNG plots (no python3)");
  sub->add_flag(
      "--no-stills", [o](int64_t) { o->stills = false; }, "Skip the renders");
  add(sub, [o, print] { return run_suite_and_print(*o, *print); });
}

}  // namespace armtwin::experiments::cli
