#include "experiments/cli/tune_command.hpp"

#include "experiments/cli/common_options.hpp"
#include "experiments/recordings/imu_log.hpp"
#include "experiments/tuning/log_streams.hpp"
#include "experiments/tuning/stream_cache.hpp"
#include "experiments/tuning/tune_bench.hpp"
#include "experiments/tuning/tune_definition.hpp"
#include "experiments/tuning/tune_job.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace armtwin::experiments::cli {

void register_tune_commands(CLI::App& app, AddAction add) {
  {
    struct Opts {
      std::string scenario, out, fusion;
      int64_t seed = -1;
      bool quiet = false;
    };
    auto o = std::make_shared<Opts>();
    auto* sub = app.add_subcommand(
        "record-stream",
        "Run a scenario (physics, chips, firmware) and record per node and 1 kHz tick the "
        "calibrated sensor sample the fusion sees, with the truth: the input of 'armtwin tune'.");
    add_scenario_argument(sub, o->scenario);
    add_out_option(sub, o->out, "Stream file (default: out/streams/<name>.stream)",
                   /*also_output=*/true);
    add_quiet_flag(sub, o->quiet, "No \"wrote\" line");
    sub->add_option("--seed", o->seed, "Replace the scenario's seed");
    sub->add_option("--fusion", o->fusion, "A [fusion] TOML file applied to the run")
        ->check(CLI::ExistingFile);
    add(sub, [o] {
      const auto s = tuning::record_scenario_stream(
          o->scenario, o->seed >= 0 ? std::optional<uint64_t>(o->seed) : std::nullopt, o->fusion);
      const std::string out = o->out.empty() ? "out/streams/" + s.scenario + ".stream" : o->out;
      const auto parent = std::filesystem::path(out).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent);
      save_stream(s, out);
      if (!o->quiet)
        std::printf("wrote %s: %zu ticks, seed %llu\n", out.c_str(), s.ticks(),
                  static_cast<unsigned long long>(s.seed));
      return 0;
    });
  }
  {
    struct Opts {
      std::string def, out, streams, shard, json;
      std::vector<std::string> merge;
      int jobs = 0;
      bool no_plot = false, quiet = false;
    };
    auto o = std::make_shared<Opts>();
    auto* sub = app.add_subcommand(
        "tune",
        "Tune fusion parameters on recorded streams and logs (coarse grid, then Nelder-Mead): "
        "writes best.toml ([fusion]), trace.csv, sensitivity.csv/.png, scores.csv (held-out) "
        "and a journal that makes a rerun resume.");
    sub->add_option("definition", o->def, "Tuning definition (TOML, docs/tuning.md)")
        ->required()
        ->check(CLI::ExistingFile);
    add_out_option(sub, o->out, "Output directory (default: out/tune/<name>)");
    add_quiet_flag(sub, o->quiet, "No progress and no summary (best.toml still has the warnings)");
    add_json_option(sub, o->json,
                    "Also write the result (best values, objectives, bound warnings) here");
    sub->add_option("--streams", o->streams,
                    "Directory of recorded streams (default: <out>/streams)");
    sub->add_option("-j,--jobs", o->jobs, "Threads (default: every core)");
    sub->add_option("--shard", o->shard,
                    "i/N: evaluate only shard i (0-based) of N of the grid, then stop");
    sub->add_option("--merge", o->merge,
                    "Output directories of shard runs: merge their journals, then finish the "
                    "search (gives exactly the unsharded result)");
    sub->add_flag("--no-plot", o->no_plot, "Do not draw sensitivity.png");
    add(sub, [o] {
      tuning::TuneDefinition def = tuning::load_tune_definition(o->def);
      if (!o->shard.empty()) {
        int i = -1, n = -1;
        char extra = 0;
        if (std::sscanf(o->shard.c_str(), "%d/%d%c", &i, &n, &extra) != 2 || n < 1 || i < 0 ||
            i >= n) {
          std::fprintf(stderr, "--shard %s: expected i/N with 0 <= i < N\n", o->shard.c_str());
          return 2;
        }
        def.search.shard_index = i;
        def.search.shard_count = n;
      }
      tuning::TuneOptions opt;
      opt.out_dir = o->out;
      opt.stream_dir = o->streams;
      opt.jobs = o->jobs;
      opt.merge_dirs = o->merge;
      opt.plot = !o->no_plot;
      opt.quiet = o->quiet;
      const tuning::TuneResult rep = tuning::run_tune(def, opt);
      if (!o->json.empty()) {
        nlohmann::json j;
        j["complete"] = rep.result.complete;
        j["points"] = rep.result.trace.size();
        j["evaluated"] = rep.result.evaluated;
        if (rep.result.complete) {
          for (size_t i = 0; i < def.params.size(); ++i)
            j["best"][def.params[i].key] = rep.best_values[i];
          j["train"] = {{"default", rep.train_default}, {"best", rep.train_best}};
          j["held_out"] = {{"default", rep.held_out_default}, {"best", rep.held_out_best}};
          j["bound_warnings"] = rep.bound_warnings;
          j["best_file"] = rep.best_file;
        }
        write_json_file(o->json, j.dump(2));
      }
      return 0;
    });
  }
  {
    struct Opts {
      std::string stream, log, format;
      double log_seconds = 60.0;
      double seconds = 5.0;
      int jobs = 2;
      int score_every = 1;
      bool cache_mahony = false;
      int lanes = 8;
    };
    auto o = std::make_shared<Opts>();
    auto* sub = app.add_subcommand(
        "tune-bench",
        "Fusion-only evaluations per minute of a recorded stream (objective: total RMS after "
        "the EKF, both nodes) or of a recorded log (--log: score_log, as `tune` scores a log "
        "entry) on N threads.");
    sub->add_option("stream", o->stream, "Stream file (armtwin record-stream)")
        ->check(CLI::ExistingFile);
    sub->add_option("--log", o->log,
                    "Instead of a stream: a log (CSV or BROAD .mat), cut or repeated to "
                    "--log-seconds")
        ->check(CLI::ExistingFile);
    sub->add_option("--format", o->format, "Format file of a CSV --log (default: BROAD's layout)")
        ->check(CLI::ExistingFile);
    sub->add_option("--log-seconds", o->log_seconds, "Length of the --log input [s]")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    sub->add_option("--seconds", o->seconds, "How long to measure")->capture_default_str();
    sub->add_option("-j,--jobs", o->jobs, "Threads")->capture_default_str();
    sub->add_option("--score-every", o->score_every, "Score every n-th tick (1: all)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    sub->add_flag("--cache-mahony", o->cache_mahony,
                  "Run Mahony once and only the EKF per evaluation, as `tune` does when no kp/ki "
                  "is tuned (the cache is built before the clock starts)");
    sub->add_option("--lanes", o->lanes,
                    "Parameter sets per batch, as `tune` batches its grid and Nelder-Mead "
                    "candidates: replayed together in SIMD lanes on AVX2 (1: one at a time)")
        ->check(CLI::Range(1, 8))
        ->capture_default_str();
    add(sub, [o] {
      if (o->stream.empty() == o->log.empty()) {
        std::fprintf(stderr, "tune-bench: give a stream file or --log FILE, not both\n");
        return 2;
      }
      if (!o->log.empty()) {
        const ImuLogFormat format =
            o->format.empty() ? broad_format() : load_imu_log_format(o->format);
        const ImuLog log = tuning::fit_log_duration(read_trial(o->log, &format), o->log_seconds);
        const tuning::BenchResult r = tuning::bench_log(log, {o->seconds, o->jobs, o->lanes});
        std::printf(
            "%s: %zu rows, %.1f s at %.0f Hz; %lld evaluations in %.2f s on %d threads = %.0f "
            "evaluations per minute (score_log, Mahony and EKF, after the EKF, every scored "
            "sample, batches of %d)\n",
            o->log.c_str(), log.rows.size(), log.rows.back().t_s - log.rows.front().t_s,
            log.rate_hz, static_cast<long long>(r.evaluations), r.wall_s, o->jobs, r.per_minute(),
            o->lanes);
        return 0;
      }
      const SensorStream s = load_stream(o->stream);
      const tuning::BenchResult r =
          tuning::bench_stream(s, {o->seconds, o->jobs, o->score_every, o->cache_mahony, o->lanes});
      std::printf(
          "%s: %zu ticks x 2 nodes; %lld evaluations in %.2f s on %d threads = %.0f "
          "evaluations per minute (%s, scoring every %d. tick, batches of %d %s)\n",
          o->stream.c_str(), s.ticks(), static_cast<long long>(r.evaluations), r.wall_s, o->jobs,
          r.per_minute(), o->cache_mahony ? "EKF only, Mahony cached" : "Mahony and EKF",
          o->score_every, o->lanes, r.in_lanes ? "in AVX2 lanes" : "one by one");
      return 0;
    });
  }
}

}  // namespace armtwin::experiments::cli
