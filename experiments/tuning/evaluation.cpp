#include "experiments/tuning/evaluation.hpp"

#include "experiments/runner/parallel.hpp"

#include <algorithm>
#include <cmath>

namespace armtwin::experiments::tuning {

FusionPair params_at(const SensorStream& s, const TuneDefinition& def,
                     const std::vector<double>* u) {
  FusionPair p{s.node[0].params, s.node[1].params};
  if (u)
    for (auto& np : p)
      for (size_t i = 0; i < def.params.size(); ++i)
        apply_param(np, def.params[i].key, to_value(def.params[i], (*u)[i]));
  return p;
}

std::vector<Evaluation> evaluate_points(const TuneDefinition& def,
                                        const std::vector<SensorStream>& streams,
                                        const MahonyCaches& caches,
                                        const std::vector<LogStream>& logs,
                                        const std::vector<const std::vector<double>*>& points,
                                        int jobs) {
  const StreamScoreOptions so = score_options(def.objective);
  const size_t ns = streams.size();
  const size_t nl = logs.size();
  const size_t np = points.size();
  // Packs of up to eight points per stream for the SIMD lanes (batch_eval.hpp), and at least one
  // pack per thread where that leaves four or more points in a pack.
  const size_t threads = thread_count(jobs);
  const size_t packs =
      ns == 0 ? 0
              : std::max({size_t{1}, (np + 7) / 8,
                          std::min((threads + ns - 1) / std::max<size_t>(ns, 1), np / 4)});
  std::vector<StreamMetrics> m(np * ns);
  std::vector<StreamMetrics> ml(np * nl);
  std::vector<LogFilter> log_params(np);
  for (size_t p = 0; p < np; ++p) log_params[p] = log_params_at(def, points[p]);
  // The scenario packs first (the longer tasks), then one task per log and point.
  parallel_for(packs * ns + np * nl, jobs, [&](size_t k) {
    if (k >= packs * ns) {
      const size_t j = k - packs * ns, p = j / nl, l = j % nl;
      ml[p * nl + l] = log_metrics(logs[l].log, log_params[p], def.objective);
      return;
    }
    const size_t pack = k / ns, s = k % ns;
    const size_t begin = pack * np / packs, end = (pack + 1) * np / packs;
    std::vector<FusionPair> params;
    for (size_t p = begin; p < end; ++p) params.push_back(params_at(streams[s], def, points[p]));
    const MahonyCache* cache = s < caches.size() ? caches[s].get() : nullptr;
    const std::vector<StreamScore> scores = evaluate_batch(streams[s], params, so, cache);
    for (size_t p = begin; p < end; ++p)
      m[p * ns + s] = stream_metrics(scores[p - begin], def.objective);
  });
  double total_weight = static_cast<double>(ns);
  for (const auto& l : logs) total_weight += l.weight;
  std::vector<Evaluation> out(points.size());
  for (size_t p = 0; p < points.size(); ++p) {
    StreamMetrics mean;
    double obj = 0.0;
    auto add = [&](const StreamMetrics& x, double w) {
      obj += w * combine(x, def.objective) / total_weight;
      mean.total_rms_deg += w * x.total_rms_deg / total_weight;
      mean.heading_rms_deg += w * x.heading_rms_deg / total_weight;
      mean.inclination_rms_deg += w * x.inclination_rms_deg / total_weight;
      mean.worst_deg = std::max(mean.worst_deg, x.worst_deg);
    };
    for (size_t s = 0; s < ns; ++s) add(m[p * ns + s], 1.0);
    for (size_t l = 0; l < nl; ++l) add(ml[p * nl + l], logs[l].weight);
    if (points[p]) out[p].u = *points[p];
    out[p].objective = std::isfinite(obj) ? obj : kBadObjective;
    out[p].extra = {mean.total_rms_deg, mean.heading_rms_deg, mean.inclination_rms_deg,
                    mean.worst_deg};
  }
  return out;
}

double stream_objective(const TuneDefinition& def, const SensorStream& s, const MahonyCache* cache,
                        const std::vector<double>* u) {
  const double v = combine(
      stream_metrics(evaluate_stream(s, params_at(s, def, u), score_options(def.objective), cache),
                     def.objective),
      def.objective);
  return std::isfinite(v) ? v : kBadObjective;
}

}  // namespace armtwin::experiments::tuning
