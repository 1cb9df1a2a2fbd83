// Fusion-only evaluations of a recorded stream: the tuner's inner loop. The figure that matters
// is evaluations per minute of a 60 s, 1 kHz, two-node stream on 2 cores (target >= 10,000):
// one evaluation per iteration; on an idle machine evaluations/minute on 2 cores is about
// 2 * 60 s / (CPU time per iteration). The stream is recorded from experiments/scenarios/
// static.toml (60 s, both nodes) on first use and cached in the working directory.
// BM_EvaluateLog is the recording case: the tuner's evaluation of a log entry (score_log, the
// rule of `armtwin log`) on the first 60 s of the shipped BROAD trial 02, batches of 8 sets.
#include "experiments/tuning/sensor_stream.hpp"
#include "experiments/tuning/batch_eval.hpp"
#include "experiments/tuning/log_streams.hpp"
#include "experiments/tuning/tuner.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {
using namespace armtwin::experiments;

const SensorStream& stream() {
  static const SensorStream s = [] {
    const std::string cache = "tuning_bench_static.stream";
    if (std::filesystem::exists(cache)) return load_stream(cache);
    SensorStream r = tuning::record_scenario_stream(
        std::string(ARMTWIN_SOURCE_DIR) + "/experiments/scenarios/static.toml", std::nullopt);
    save_stream(r, cache);
    return r;
  }();
  return s;
}

const std::array<armtwin::fusion::MahonyEkfParams<float>, 2>& recorded_params() {
  static const std::array<armtwin::fusion::MahonyEkfParams<float>, 2> p{stream().node[0].params,
                                                                        stream().node[1].params};
  return p;
}

// The Mahony run a tuner makes once per stream when only EKF parameters are tuned.
const MahonyCache& mahony_cache() {
  static const MahonyCache c(stream(), recorded_params());
  return c;
}

// kMethod: the estimate scored (kAfter: Mahony-EKF, which runs the EKF; kBefore: Mahony alone).
// kEvery: score every n-th tick (1: as the runner; 10: the fusion at 1 kHz, scoring at 100 Hz).
// kCached: with a MahonyCache (only EKF parameters tuned: the EKF alone runs per evaluation; the
// cache is built once per stream, outside the timing, see BM_BuildMahonyCache).
template <int kMethod, int kEvery, bool kCached>
void BM_EvaluateTotal(benchmark::State& st) {
  const SensorStream& s = stream();
  const auto& p = recorded_params();
  const MahonyCache* cache = kCached ? &mahony_cache() : nullptr;
  StreamScoreOptions so;
  so.method[kMethod == kAfter ? kBefore : kAfter] = false;
  so.euler = false;
  so.score_every = kEvery;
  for (auto _ : st) {
    auto r = evaluate_stream(s, p, so, cache);
    benchmark::DoNotOptimize(r);
  }
  st.counters["evals_per_min"] =
      benchmark::Counter(60.0 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
// A benchmark template over (method, every, cached or lanes), in real time on one and two threads.
#define ARMTWIN_TEMPLATE_BENCH(bench, method, every, third) \
  BENCHMARK_TEMPLATE(bench, method, every, third)           \
      ->Unit(benchmark::kMillisecond)                       \
      ->UseRealTime()                                       \
      ->Threads(1)                                          \
      ->Threads(2)
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateTotal, kAfter, 1, false);
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateTotal, kAfter, 10, false);
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateTotal, kBefore, 1, false);
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateTotal, kBefore, 10, false);
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateTotal, kAfter, 1, true);
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateTotal, kAfter, 10, true);

// A batch of kLanes parameter sets (different kp, ki, q and r0 per set, as a grid chunk or
// Nelder-Mead's speculative candidates) through evaluate_batch: in SIMD lanes when the CPU has
// AVX2. evals_per_min counts every set of the batch.
template <int kMethod, int kEvery, int kLanes>
void BM_EvaluateBatch(benchmark::State& st) {
  const SensorStream& s = stream();
  const std::vector<tuning::FusionPair> batch =
      tuning::benchmark_batch(recorded_params(), kLanes, true);
  StreamScoreOptions so;
  so.method[kMethod == kAfter ? kBefore : kAfter] = false;
  so.euler = false;
  so.score_every = kEvery;
  for (auto _ : st) {
    auto r = tuning::evaluate_batch(s, batch, so);
    benchmark::DoNotOptimize(r);
  }
  st.counters["evals_per_min"] = benchmark::Counter(
      60.0 * kLanes * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
  st.SetLabel(tuning::lanes_available() ? "AVX2 lanes" : "one by one (no AVX2)");
}
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateBatch, kAfter, 1, 8);
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateBatch, kAfter, 10, 8);
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateBatch, kBefore, 1, 8);
ARMTWIN_TEMPLATE_BENCH(BM_EvaluateBatch, kAfter, 1, 4);

// The first 60 s of a shipped BROAD trial (about 17,000 rows at 286 Hz), read once.
const ImuLog& broad_log() {
  static const ImuLog log = tuning::fit_log_duration(read_trial(tuning::find_trial("02")), 60.0);
  return log;
}

// A batch of 8 parameter sets (the defaults with kp, ki, q and r0 scaled per set) through the
// tuner's log evaluation, one after the other on each thread as `tune` runs its (log, point)
// tasks. evals_per_min counts every set.
void BM_EvaluateLog(benchmark::State& st) {
  const ImuLog& log = broad_log();
  const armtwin::experiments::LogFusionParams base{};
  std::vector<armtwin::experiments::LogFilter> batch;
  for (const auto& p : tuning::benchmark_batch({base, base}, 8, true)) {
    batch.emplace_back();
    batch.back().mahony_ekf = p[0];
  }
  const tuning::ObjectiveSpec objective;
  for (auto _ : st) {
    for (const auto& p : batch) {
      auto m = tuning::log_metrics(log, p, objective);
      benchmark::DoNotOptimize(m);
    }
  }
  st.counters["evals_per_min"] = benchmark::Counter(
      60.0 * static_cast<double>(batch.size()) * static_cast<double>(st.iterations()),
      benchmark::Counter::kIsRate);
  st.SetLabel(std::to_string(log.rows.size()) + " rows");
}
BENCHMARK(BM_EvaluateLog)->Unit(benchmark::kMillisecond)->UseRealTime()->Threads(1)->Threads(2);

// Building the cache: one Mahony pass over both nodes of the stream.
void BM_BuildMahonyCache(benchmark::State& st) {
  const SensorStream& s = stream();
  for (auto _ : st) {
    MahonyCache c(s, recorded_params());
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_BuildMahonyCache)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
