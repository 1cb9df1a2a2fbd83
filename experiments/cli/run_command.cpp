#include "experiments/cli/run_command.hpp"

#include "experiments/cli/common_options.hpp"
#include "experiments/runner/progress.hpp"
#include "experiments/runner/run_config.hpp"

#include <cstdio>
#include <memory>
#include <numbers>

namespace armtwin::experiments::cli {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}

void print_run_table(const RunResult& r) {
  std::printf("%s: %.1f s simulated in %.2f s, %lld samples scored, host frames %llu (lost %llu)\n",
              r.name.c_str(), r.duration_s, r.wall_s, static_cast<long long>(r.scored_samples),
              static_cast<unsigned long long>(r.host_frames),
              static_cast<unsigned long long>(r.host_frames_lost));
  std::printf("  %-10s %-7s %26s %26s %26s %10s\n", "node", "method", "roll err mean/rms/max",
              "pitch err mean/rms/max", "yaw err mean/rms/max", "total rms");
  for (int n = 0; n < 2; ++n) {
    for (int m = 0; m < 2; ++m) {
      const NodeScore& s = r.node[n][m];
      std::printf("  %-10s %-7s", kNodeKeys[n], kMethodKeys[m]);
      for (int a = 0; a < 3; ++a)
        std::printf(" %8.3f/%7.3f/%8.3f  ", s.rpy[a].mean() * kRadToDeg, s.rpy[a].rms() * kRadToDeg,
                    s.rpy[a].max_abs() * kRadToDeg);
      std::printf(" %8.3f\n", s.total.rms() * kRadToDeg);
    }
  }
  if (r.joints_scored) {
    std::printf("  elbow flexion error rms: paper's way %.3f deg, relative rotation %.3f deg\n",
                r.joint[0][0].rms() * kRadToDeg, r.joint[1][0].rms() * kRadToDeg);
  }
  for (const auto& line : r.faults.summary()) std::printf("  %s\n", line.c_str());
  if (!r.rig_moves.empty()) {
    double worst[2][2] = {};
    for (const auto& mv : r.rig_moves)
      for (int n = 0; n < 2; ++n)
        for (int m = 0; m < 2; ++m) worst[n][m] = std::max(worst[n][m], mv.est[n][m].overshoot_rad);
    std::printf(
        "  rig: %zu moves; worst overshoot [deg] upper arm %.3f -> %.3f, forearm %.3f -> %.3f "
        "(before -> after)\n",
        r.rig_moves.size(), worst[0][0] * kRadToDeg, worst[0][1] * kRadToDeg,
        worst[1][0] * kRadToDeg, worst[1][1] * kRadToDeg);
  }
}

void register_run_command(CLI::App& app, AddAction add) {
  struct Opts {
    std::string scenario, out, fusion, json;
    int every = 10;
    bool quiet = false;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand(
      "run",
      "Run one scenario end to end: physics truth -> virtual ICM-20602/AK8975 -> the node firmware "
      "(host build, Mahony-EKF at 1 kHz) -> errors against truth. Writes metrics.json, series.csv "
      "and the scenario used into the output directory.");
  add_scenario_argument(sub, o->scenario);
  add_out_option(sub, o->out, "Output directory (default: out/<scenario name>)");
  add_quiet_flag(sub, o->quiet, "No progress bar and no table (errors still go to stderr)");
  add_json_option(sub, o->json, "Also write the run's metrics (metrics.json's content) here");
  sub->add_option("--series-every", o->every, "Keep every n-th 1 kHz tick in series.csv")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option(
         "--fusion", o->fusion,
         "A [fusion] TOML file (e.g. armtwin tune's best.toml) applied over the scenario's")
      ->check(CLI::ExistingFile);
  add(sub, [o] {
    const Scenario sc = load_scenario(o->scenario);
    RunConfig rc = load_run_config(sc);
    if (!o->fusion.empty()) apply_fusion_file(o->fusion, rc);
    RunOutputs out;
    out.dir = o->out.empty() ? "out/" + sc.name : o->out;
    out.series_every = o->every;
    // On a terminal the runner draws its bar; otherwise one line for the run's one stage.
    const ProgressMode mode = progress_mode(o->quiet);
    out.progress = mode == ProgressMode::kBar;
    Progress lines(mode == ProgressMode::kLines ? mode : ProgressMode::kOff, "run");
    lines.stage(sc.name + ": physics, chips, firmware, scores");
    const RunResult r = run_scenario(sc, rc, out);
    lines.end_stage();
    write_json_file(o->json, r.to_json().dump(2));
    if (r.faults.failed()) {
      // No table of errors for a node that gave none: the reasons, and exit 1.
      for (const auto& why : r.faults.failures)
        std::fprintf(stderr, "run failed: %s\n", why.c_str());
      for (const auto& line : r.faults.summary()) std::fprintf(stderr, "  %s\n", line.c_str());
      if (!o->quiet)
        std::printf("wrote %s/metrics.json (\"failures\" says why), series.csv, scenario.toml\n",
                    out.dir.c_str());
      return 1;
    }
    if (o->quiet) return 0;
    print_run_table(r);
    std::printf("wrote %s/metrics.json, series.csv, scenario.toml\n", out.dir.c_str());
    return 0;
  });
}

}  // namespace armtwin::experiments::cli
