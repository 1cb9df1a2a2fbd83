#include "experiments/cli/gates_command.hpp"

#include "experiments/cli/common_options.hpp"
#include "experiments/gates/gate_reports.hpp"
#include "experiments/gates/gates.hpp"
#include "sim/io/text_io.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace armtwin::experiments::cli {

void register_gates_command(CLI::App& app, AddAction add) {
  struct Opts {
    std::string file, fusion, junit, json, baseline;
    bool update_baseline = false;
    double baseline_tolerance = gates::kBaselineRelativeTolerance;
    int jobs = 0;
    bool quiet = false;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand(
      "gates",
      "Run accuracy gates (docs/gates.md): prints a table of each gate's value, threshold and "
      "margin; exit 0 all passed, 1 a gate failed (or a metric changed against --baseline), 2 "
      "bad input.");
  sub->add_option("gates", o->file, "Gates file (TOML)")->required();
  sub->add_option("--fusion", o->fusion, "A [fusion] TOML file applied to every run");
  sub->add_option("-j,--jobs", o->jobs, "Scenarios run in parallel (default: every core)");
  sub->add_option("--junit", o->junit,
                  "Also write a JUnit XML report here (one testcase per gate), for CI test views");
  add_json_option(sub, o->json, "Also write the gates' results here");
  sub->add_option("--baseline", o->baseline,
                  "Compare every metric of the gated runs with this CSV (scenario,metric,value,"
                  "tolerance) and list each change beyond its tolerance; a change exits 1");
  sub->add_flag("--update-baseline", o->update_baseline,
                "With --baseline: rewrite the file with the present values (kept tolerances)")
      ->needs("--baseline");
  sub->add_option("--baseline-tolerance", o->baseline_tolerance,
                  "Relative tolerance of a baseline row with an empty tolerance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_quiet_flag(sub, o->quiet, "No progress lines");
  add(sub, [o] {
    try {
      if (!std::filesystem::exists(o->file))
        throw std::runtime_error(o->file + ": no such gates file");
      if (!o->fusion.empty() && !std::filesystem::exists(o->fusion))
        throw std::runtime_error(o->fusion + ": no such fusion file");
      // Read before any run: a malformed baseline is bad input, found in a second.
      std::vector<gates::BaselineRow> baseline;
      if (!o->baseline.empty() && (!o->update_baseline || std::filesystem::exists(o->baseline)))
        baseline = gates::load_baseline(o->baseline);
      const auto gf = gates::load_gates(o->file);
      gates::GatesOptions opt;
      opt.jobs = o->jobs;
      opt.fusion_file = o->fusion;
      opt.quiet = o->quiet;
      std::vector<gates::RunMetrics> runs;
      const auto results = gates::run_gates(gf, opt, &runs);
      std::fputs(gates::gates_table(results).c_str(), stdout);
      if (!o->junit.empty()) {
        write_output_file(o->junit,
                          gates::junit_xml(std::filesystem::path(o->file).stem().string(), results),
                          o->quiet);
      }
      write_json_file(o->json, gates::gates_json(results).dump(2));
      bool changed = false;
      if (!o->baseline.empty()) {
        const auto now = gates::baseline_rows(runs);
        const auto changes = gates::compare_baseline(baseline, now, o->baseline_tolerance);
        if (o->update_baseline) {
          sim::io::write_file_atomically(o->baseline, gates::baseline_csv(o->file, now, baseline));
          std::printf("wrote %s: %zu metrics, %zu changed\n", o->baseline.c_str(), now.size(),
                      changes.size());
        } else {
          std::fputs(gates::baseline_changes_text(changes).c_str(), stdout);
          changed = !changes.empty();
        }
      }
      return gates::all_passed(results) && !changed ? 0 : 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gates: %s\n", e.what());
      return 2;
    }
  });
}

}  // namespace armtwin::experiments::cli
