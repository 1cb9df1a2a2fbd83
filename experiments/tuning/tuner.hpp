// Tuning the fusion against truth on recorded sensor streams: a parameter space with bounds and
// log scaling, an objective over several streams, a coarse grid then Nelder-Mead, a journal that
// makes a search resumable and shardable. docs/tuning.md describes the files. This header
// gathers the parts; each has its own:
//   params.hpp           the tuned keys, their bounds and the unit cube
//   objective.hpp        one parameter set's score on one stream
//   journal.hpp          every evaluation, keyed by its exact point
//   search.hpp           grid and Nelder-Mead on an abstract batch objective
//   tune_definition.hpp  the definition file and its fingerprint
//   stream_cache.hpp     streams recorded once and reused, Mahony caches
//   evaluation.hpp       the definition's objective at points, over streams and logs
//   tune_job.hpp         the whole tune (run_tune)
//   tune_outputs.hpp     the text of its output files
// and, outside it, tune_bench.hpp (the timing loops of `armtwin tune-bench`).
#pragma once

#include "experiments/tuning/journal.hpp"
#include "experiments/tuning/objective.hpp"
#include "experiments/tuning/params.hpp"
#include "experiments/tuning/search.hpp"
#include "experiments/tuning/stream_cache.hpp"
#include "experiments/tuning/tune_definition.hpp"
#include "experiments/tuning/tune_job.hpp"
