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

// index,phase,<params>,objective,<extras>: one row per traced point, the parameters' values in
// columns named with their units (param_column: "kp_rad_s").
std::string trace_csv(const TuneDefinition& def, const std::vector<TraceRow>& rows);

// The sensitivity probes: per parameter, the best point with that coordinate moved across an
// interval of +-sensitivity_span (shifted inside the cube) and at the optimum itself.
struct SensitivityProbe {
  size_t dim = 0;         // the parameter moved
  std::vector<double> u;  // the point
};
std::vector<SensitivityProbe> sensitivity_probes(const TuneDefinition& def,
                                                 const std::vector<double>& best_u);
// param,unit,value,objective,<extras>,is_optimum per probe (unit: the param's SI unit, "" for
// none); every probe must be in the journal.
std::string sensitivity_csv(const TuneDefinition& def, const std::vector<SensitivityProbe>& probes,
                            const Journal& journal, const std::vector<double>& best_u);

// A result within this fraction of its search range of a limit sits on that bound: the search
// could not go further, so the best value may lie beyond it. Measured in the search's unit cube
// (log10 of the value for a log parameter), so "1 %" means the same on every scale.
inline constexpr double kBoundTolerance = 0.01;

// One line per parameter of `best_u` (a point of the unit cube) that sits on a bound, e.g.
// "kp = 0.05 sits on the lower limit of its range [0.05, 10]: the best value may lie below it;
// widen the range if the parameter allows". Empty when none does.
std::vector<std::string> bound_warnings(const TuneDefinition& def,
                                        const std::vector<double>& best_u);

// best.toml: comments (source, points, train and held-out objective, a "# warning: " line per
// bound warning of `rep`) and a [fusion] table of the tuned keys at `best` (the untuned axes of a
// vector key as they are in `best`).
std::string best_toml(const TuneDefinition& def, const TuneResult& rep,
                      const fusion::FilterSettings<float>& best);

// set,scenario,seed,objective_default,objective_best per entry.
std::string scores_csv(const std::vector<EntryScore>& entries);

// The lines `armtwin tune` prints after a complete search, to stdout.
void print_summary(const TuneDefinition& def, const TuneResult& rep, bool has_held_out,
                   const std::string& out_dir);

}  // namespace armtwin::experiments::tuning
