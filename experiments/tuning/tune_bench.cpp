#include "experiments/tuning/tune_bench.hpp"

#include "experiments/runner/parallel.hpp"
#include "experiments/tuning/batch_eval.hpp"
#include "experiments/tuning/log_streams.hpp"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <optional>
#include <vector>

namespace armtwin::experiments::tuning {

BenchResult bench_stream(const SensorStream& s, const StreamBenchOptions& o) {
  const FusionPair p{s.node[0].params, s.node[1].params};
  std::optional<MahonyCache> cache;
  if (o.cache_mahony) cache.emplace(s, p);
  // With a cache, only EKF parameters may differ (the cache serves one Mahony run).
  const std::vector<FusionPair> batch = benchmark_batch(p, o.lanes, !o.cache_mahony);
  StreamScoreOptions so;
  so.method[kBefore] = false;
  so.euler = false;
  so.score_every = o.score_every;
  std::atomic<int64_t> done{0};
  const auto t0 = std::chrono::steady_clock::now();
  const auto until = t0 + std::chrono::duration<double>(o.seconds);
  parallel_for(static_cast<size_t>(o.jobs), o.jobs, [&](size_t) {
    while (std::chrono::steady_clock::now() < until) {
      const auto sc = evaluate_batch(s, batch, so, cache ? &*cache : nullptr);
      if (sc[0][0][kAfter].total.count() < 0) std::abort();  // keep the work observable
      done += o.lanes;
    }
  });
  BenchResult r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.evaluations = done.load();
  // As evaluate_batch decides: the CPU and the pack size, and whether the sets are ones the
  // lanes mirror (the paper's form) on both nodes.
  r.in_lanes = pack_uses_lanes(o.lanes, cache.has_value());
  for (int n = 0; n < 2 && r.in_lanes; ++n) {
    std::vector<const fusion::MahonyEkfParams<float>*> sets;
    for (const auto& b : batch) sets.push_back(&b[static_cast<size_t>(n)]);
    r.in_lanes =
        lanes_apply(s.node[static_cast<size_t>(n)], sets.data(), static_cast<int>(sets.size()), so);
  }
  return r;
}

BenchResult bench_log(const ImuLog& log, const LogBenchOptions& o) {
  const LogFusionParams base{};
  const std::vector<FusionPair> scaled = benchmark_batch({base, base}, o.lanes, true);
  std::vector<LogFilter> batch(scaled.size());
  for (size_t i = 0; i < scaled.size(); ++i) batch[i].mahony_ekf = scaled[i][0];
  const ObjectiveSpec objective;
  std::atomic<int64_t> done{0};
  const auto t0 = std::chrono::steady_clock::now();
  const auto until = t0 + std::chrono::duration<double>(o.seconds);
  parallel_for(static_cast<size_t>(o.jobs), o.jobs, [&](size_t) {
    while (std::chrono::steady_clock::now() < until) {
      for (const auto& p : batch)
        if (!(log_metrics(log, p, objective).total_rms_deg >= 0.0))
          std::abort();  // keep the work observable
      done += static_cast<int64_t>(batch.size());
    }
  });
  BenchResult r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.evaluations = done.load();
  return r;
}

}  // namespace armtwin::experiments::tuning
