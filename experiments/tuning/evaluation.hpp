// A definition's objective at points of the unit cube, over its simulated streams and logs:
// the points packed eight at a time per stream for the SIMD lanes (batch_eval.hpp), logs one
// (log, point) task each, everything on the one thread pool.
#pragma once

#include "experiments/tuning/batch_eval.hpp"
#include "experiments/tuning/log_streams.hpp"
#include "experiments/tuning/stream_cache.hpp"
#include "experiments/tuning/tune_definition.hpp"

#include <vector>

namespace armtwin::experiments::tuning {

// The two nodes' parameter sets at point u: the stream's own with each tuned key set to its
// value at u; u null: the stream's own.
FusionPair params_at(const SensorStream& s, const TuneDefinition& def,
                     const std::vector<double>* u);

// Per point (null: the streams' own parameters, a log's the defaults): the objective (the
// weighted mean over the scenario streams, weight 1 each, and the logs) and the weighted mean
// metrics as extras, the worst their maximum. Evaluation::u is the point (empty for null).
std::vector<Evaluation> evaluate_points(const TuneDefinition& def,
                                        const std::vector<SensorStream>& streams,
                                        const MahonyCaches& caches,
                                        const std::vector<LogStream>& logs,
                                        const std::vector<const std::vector<double>*>& points,
                                        int jobs);

// The objective of one stream at point u (null: its own parameters), with its cache (made for
// this stream object, or null).
double stream_objective(const TuneDefinition& def, const SensorStream& s, const MahonyCache* cache,
                        const std::vector<double>* u);

}  // namespace armtwin::experiments::tuning
