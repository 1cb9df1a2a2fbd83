// The text of a tune's output files (trace.csv, sensitivity.csv, best.toml, scores.csv) and its
// printed summary; docs/tuning.md's table describes each.
#pragma once

#include "experiments/tuning/journal.hpp"
#include "experiments/tuning/tune_job.hpp"
#include "fusion/algorithm.hpp"

#include <string>
#include <vector>

namespace armtwin::experiments::tuning {

// A number as the output files write it: 9 significant digits ("%.9g").
std::string format_number(double v);

// index,phase,<params>,objective,<extras>: one row per traced point, the parameters' values.
std::string trace_csv(const TuneDefinition& def, const std::vector<TraceRow>& rows);

// The sensitivity probes: per parameter, the best point with that coordinate moved across an
// interval of +-sensitivity_span (shifted inside the cube) and at the optimum itself.
struct SensitivityProbe {
  size_t dim = 0;         // the parameter moved
  std::vector<double> u;  // the point
};
std::vector<SensitivityProbe> sensitivity_probes(const TuneDefinition& def,
                                                 const std::vector<double>& best_u);
// param,value,objective,<extras>,is_optimum per probe; every probe must be in the journal.
std::string sensitivity_csv(const TuneDefinition& def, const std::vector<SensitivityProbe>& probes,
                            const Journal& journal, const std::vector<double>& best_u);

// best.toml: comments (source, points, train and held-out objective) and a [fusion] table of the
// tuned keys at `best` (the untuned axes of a vector key as they are in `best`).
std::string best_toml(const TuneDefinition& def, const TuneReport& rep,
                      const fusion::FilterSettings<float>& best);

// set,scenario,seed,objective_default,objective_best per entry.
std::string scores_csv(const std::vector<EntryScore>& entries);

// The lines `armtwin tune` prints after a complete search, to stdout.
void print_summary(const TuneDefinition& def, const TuneReport& rep, bool has_held_out,
                   const std::string& out_dir);

}  // namespace armtwin::experiments::tuning
