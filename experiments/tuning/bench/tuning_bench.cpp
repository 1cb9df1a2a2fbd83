// Fusion-only evaluations of a recorded stream: the tuner's inner loop. The figure that matters
// is evaluations per minute of a 60 s, 1 kHz, two-node stream on 2 cores (target >= 10,000):
// this benchmark runs one evaluation per iteration per thread; evaluations/minute =
// threads * 60 / (real time per iteration). The stream is synthetic-free: it is recorded from
// experiments/scenarios/static.toml (60 s) on first use, cached in the build tree.
#include "experiments/runner/sensor_stream.hpp"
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

void BM_EvaluateAfterTotal(benchmark::State& st) {
  const SensorStream& s = stream();
  const std::array<armtwin::fusion::MahonyEkfParams<float>, 2> p{s.node[0].params,
                                                                 s.node[1].params};
  StreamScoreOptions so;
  so.method[kBefore] = false;
  so.euler = false;
  for (auto _ : st) {
    auto r = evaluate_stream(s, p, so);
    benchmark::DoNotOptimize(r);
  }
  st.counters["evals_per_min"] =
      benchmark::Counter(60.0 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EvaluateAfterTotal)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Threads(1)
    ->Threads(2);

void BM_EvaluateBeforeTotal(benchmark::State& st) {
  const SensorStream& s = stream();
  const std::array<armtwin::fusion::MahonyEkfParams<float>, 2> p{s.node[0].params,
                                                                 s.node[1].params};
  StreamScoreOptions so;
  so.method[kAfter] = false;
  so.euler = false;
  for (auto _ : st) {
    auto r = evaluate_stream(s, p, so);
    benchmark::DoNotOptimize(r);
  }
  st.counters["evals_per_min"] =
      benchmark::Counter(60.0 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EvaluateBeforeTotal)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Threads(1)
    ->Threads(2);

}  // namespace

BENCHMARK_MAIN();
