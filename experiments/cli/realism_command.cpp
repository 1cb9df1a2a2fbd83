#include "experiments/cli/realism_command.hpp"

#include "experiments/cli/common_options.hpp"
#include "experiments/realism/realism.hpp"
#include "sim/io/data_dir.hpp"
#include "sim/io/text_io.hpp"

#include <unistd.h>
#include <cstdio>
#include <memory>

namespace armtwin::experiments::cli {

void register_realism_command(CLI::App& app, AddAction add) {
  struct Options {
    realism::RealismOptions run;
    std::string category, json;
    bool no_plots = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  o->run.dir = sim::io::broad_dir();
  o->run.out_dir = "out/realism";
  o->run.tuned_file = sim::io::data_path("experiments/realism/tuned_rig_and_arm.toml");
  auto* sub = app.add_subcommand(
      "realism",
      "Every recording of DIR (BROAD-format CSV or MAT trials) beside its synthetic twin: the "
      "reference trajectory as truth, the sensor identified from the rest segments, the "
      "category's disturbance fitted, then the same filters scored on both (docs/realism.md).");
  sub->add_option("dir", o->run.dir, "Directory of trials (*.csv, *.mat)")->capture_default_str();
  add_out_option(sub, o->run.out_dir,
                 "Output directory (index.html, realism.json, per-trial sensor.toml, traces, plots)")
      ->capture_default_str();
  sub->add_option("--seeds", o->run.seeds, "Synthetic seeds per trial")->capture_default_str();
  sub->add_option("--seed", o->run.seed, "First seed")->capture_default_str();
  sub->add_option("--fusion", o->run.tuned_file,
                  "The tuned filter (c): a [fusion] table such as best.toml; \"\" leaves it out")
      ->capture_default_str();
  sub->add_option("--format", o->run.format_file,
                  "Format file for CSV trials (docs/recordings.md)");
  sub->add_option("--category", o->category,
                  "Force the category of every trial: undisturbed, tapping, vibration, "
                  "stationary_magnet, attached_magnet (default: from each file's name)");
  sub->add_option("-j,--jobs", o->run.jobs, "Threads (0: every core)")->capture_default_str();
  add_json_option(sub, o->json, "Also write the per-trial, per-filter scores here");
  sub->add_flag("--no-plots", o->no_plots, "Skip the error-trace plots (no python needed)");
  sub->add_option("--python", o->run.python, "Python with matplotlib for the plots")
      ->capture_default_str();
  add_quiet_flag(sub, o->quiet, "No progress; print only the output path");
  add(sub, [o] {
    realism::RealismOptions r = o->run;
    if (!o->category.empty()) r.category = realism::parse_category(o->category);
    r.plots = !o->no_plots;
    Progress progress(progress_mode(o->quiet), "realism");
    r.progress = &progress;
    const auto trials = realism::run_realism(r);
    progress.end_stage();
    write_json_file(o->json, realism::to_json(trials).dump(2));
    if (!o->quiet) std::fputs(realism::format_table(trials).c_str(), stdout);
    std::printf("%s/index.html\n", r.out_dir.c_str());
    return 0;
  });
}

}  // namespace armtwin::experiments::cli
