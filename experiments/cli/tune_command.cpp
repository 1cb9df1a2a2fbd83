#include "experiments/cli/tune_command.hpp"

#include "experiments/gates/gates.hpp"
#include "experiments/scenario/scenario.hpp"
#include "experiments/tuning/batch_eval.hpp"
#include "experiments/tuning/log_streams.hpp"
#include "experiments/tuning/tuner.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace armtwin::experiments::cli {
namespace {

// tune-bench --log: batches of `lanes` parameter sets (the defaults with kp, ki, q and r0 scaled
// per set, as benchmark_batch scales a stream's), each set through the tuner's log evaluation
// (score_log and its trace's worst sample), on `jobs` threads.
template <typename Opts>
int bench_log(const Opts& o) {
  const ImuLogFormat format = o.format.empty() ? broad_format() : load_imu_log_format(o.format);
  const ImuLog log = tuning::fit_log_duration(read_trial(o.log, &format), o.log_seconds);
  const LogFusionParams base{};
  const std::vector<tuning::NodeParams> scaled =
      tuning::benchmark_batch({base, base}, o.lanes, true);
  std::vector<LogFilter> batch(scaled.size());
  for (size_t i = 0; i < scaled.size(); ++i) batch[i].mahony_ekf = scaled[i][0];
  tuning::ObjectiveSpec objective;
  std::atomic<int64_t> done{0};
  const auto t0 = std::chrono::steady_clock::now();
  const auto until = t0 + std::chrono::duration<double>(o.seconds);
  tuning::parallel_for(static_cast<size_t>(o.jobs), o.jobs, [&](size_t) {
    while (std::chrono::steady_clock::now() < until) {
      for (const auto& p : batch)
        if (!(tuning::log_metrics(log, p, objective).total_rms_deg >= 0.0))
          std::abort();  // keep the work observable
      done += static_cast<int64_t>(batch.size());
    }
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "%s: %zu rows, %.1f s at %.0f Hz; %lld evaluations in %.2f s on %d threads = %.0f "
      "evaluations per minute (score_log, Mahony and EKF, after the EKF, every scored sample, "
      "batches of %d)\n",
      o.log.c_str(), log.rows.size(), log.rows.back().t_s - log.rows.front().t_s, log.rate_hz,
      static_cast<long long>(done.load()), wall, o.jobs,
      static_cast<double>(done.load()) / wall * 60.0, o.lanes);
  return 0;
}

}  // namespace

void register_tune_commands(CLI::App& app,
                            std::function<void(CLI::App*, std::function<int()>)> add) {
  {
    struct Opts {
      std::string scenario, out, fusion;
      int64_t seed = -1;
    };
    auto o = std::make_shared<Opts>();
    auto* sub = app.add_subcommand(
        "record-stream",
        "Run a scenario (physics, chips, firmware) and record per node and 1 kHz tick the "
        "calibrated sensor sample the fusion sees, with the truth: the input of 'armtwin tune'.");
    sub->add_option("scenario", o->scenario, "Scenario file (TOML)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("-o,--output", o->out, "Stream file (default: out/streams/<name>.stream)");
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
      std::printf("wrote %s: %zu ticks, seed %llu\n", out.c_str(), s.ticks(),
                  static_cast<unsigned long long>(s.seed));
      return 0;
    });
  }
  {
    struct Opts {
      std::string def, out, streams, shard;
      std::vector<std::string> merge;
      int jobs = 0;
      bool no_plot = false;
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
    sub->add_option("-o,--out", o->out, "Output directory (default: out/tune/<name>)");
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
      tuning::run_tune(def, opt);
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
      if (!o->log.empty()) return bench_log(*o);
      const SensorStream s = load_stream(o->stream);
      const std::array<fusion::MahonyEkfParams<float>, 2> p{s.node[0].params, s.node[1].params};
      std::optional<MahonyCache> cache;
      if (o->cache_mahony) cache.emplace(s, p);
      // With a cache, only EKF parameters may differ (the cache serves one Mahony run).
      const std::vector<tuning::NodeParams> batch =
          tuning::benchmark_batch(p, o->lanes, !o->cache_mahony);
      StreamScoreOptions so;
      so.method[kBefore] = false;
      so.euler = false;
      so.score_every = o->score_every;
      std::atomic<int64_t> done{0};
      const auto t0 = std::chrono::steady_clock::now();
      const auto until = t0 + std::chrono::duration<double>(o->seconds);
      tuning::parallel_for(static_cast<size_t>(o->jobs), o->jobs, [&](size_t) {
        while (std::chrono::steady_clock::now() < until) {
          const auto sc = tuning::evaluate_batch(s, batch, so, cache ? &*cache : nullptr);
          if (sc[0][0][kAfter].total.count() < 0) std::abort();  // keep the work observable
          done += o->lanes;
        }
      });
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // As evaluate_batch decides: the CPU and the pack size, and whether the sets are ones the
      // lanes mirror (the paper's form) on both nodes.
      bool lanes = tuning::pack_uses_lanes(o->lanes, cache.has_value());
      for (int n = 0; n < 2 && lanes; ++n) {
        std::vector<const fusion::MahonyEkfParams<float>*> sets;
        for (const auto& b : batch) sets.push_back(&b[static_cast<size_t>(n)]);
        lanes = tuning::lanes_apply(s.node[static_cast<size_t>(n)], sets.data(),
                                    static_cast<int>(sets.size()), so);
      }
      std::printf(
          "%s: %zu ticks x 2 nodes; %lld evaluations in %.2f s on %d threads = %.0f "
          "evaluations per minute (%s, scoring every %d. tick, batches of %d %s)\n",
          o->stream.c_str(), s.ticks(), static_cast<long long>(done.load()), wall, o->jobs,
          static_cast<double>(done.load()) / wall * 60.0,
          cache ? "EKF only, Mahony cached" : "Mahony and EKF", o->score_every, o->lanes,
          lanes ? "in AVX2 lanes" : "one by one");
      return 0;
    });
  }
  {
    struct Opts {
      std::string file, fusion;
      int jobs = 0;
      bool quiet = false;
    };
    auto o = std::make_shared<Opts>();
    auto* sub = app.add_subcommand(
        "gates",
        "Run accuracy gates (docs/gates.md): prints a table of each gate's value, threshold and "
        "margin; exit 0 all passed, 1 a gate failed, 2 bad input.");
    sub->add_option("gates", o->file, "Gates file (TOML)")->required();
    sub->add_option("--fusion", o->fusion, "A [fusion] TOML file applied to every run");
    sub->add_option("-j,--jobs", o->jobs, "Scenarios run in parallel (default: every core)");
    sub->add_flag("-q,--quiet", o->quiet, "No progress lines");
    add(sub, [o] {
      try {
        if (!std::filesystem::exists(o->file))
          throw std::runtime_error(o->file + ": no such gates file");
        if (!o->fusion.empty() && !std::filesystem::exists(o->fusion))
          throw std::runtime_error(o->fusion + ": no such fusion file");
        const auto gf = gates::load_gates(o->file);
        gates::GatesOptions opt;
        opt.jobs = o->jobs;
        opt.fusion_file = o->fusion;
        opt.quiet = o->quiet;
        const auto results = gates::run_gates(gf, opt);
        std::fputs(gates::gates_table(results).c_str(), stdout);
        return gates::all_passed(results) ? 0 : 1;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "gates: %s\n", e.what());
        return 2;
      }
    });
  }
}

}  // namespace armtwin::experiments::cli
