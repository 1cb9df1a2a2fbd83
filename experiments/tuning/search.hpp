// The search, on an abstract batch objective over the unit cube: a coarse grid (shardable), then
// Nelder-Mead from its best point, every point looked up in the journal first.
#pragma once

#include "experiments/tuning/journal.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace armtwin::experiments::tuning {

// Evaluates a batch of points (any order, any threads); returns objective + extras per point.
using BatchObjective =
    std::function<std::vector<Evaluation>(const std::vector<std::vector<double>>& points)>;

struct SearchConfig {
  int grid = 5;         // points per dimension of the coarse grid (0 or 1: no grid)
  int max_evals = 200;  // Nelder-Mead evaluations after the grid
  double step = 0.15;   // initial simplex edge in the unit cube
  double f_tol = 1e-6;  // stop when the simplex's objective spread is below this
  double x_tol = 1e-4;  // ... and its size in the unit cube below this
  uint64_t seed = 1;    // orientation and signs of the initial simplex
  int shard_index = 0, shard_count = 1;  // >1: evaluate only this shard of the grid, then stop
  std::vector<double> start_u;           // Nelder-Mead start when there is no grid
};

struct TraceRow {
  int index = 0;
  std::string phase;  // grid, simplex, nm, sensitivity
  Evaluation eval;
};

struct SearchResult {
  Evaluation best;
  std::vector<TraceRow> trace;  // in the search's own deterministic order
  int evaluated = 0;            // new evaluations in this run (journal misses)
  bool complete = true;         // false for a grid shard
};

// Grid (this shard of it), then Nelder-Mead from the best grid point. `journal` may be null.
SearchResult search(int dims, const BatchObjective& f, const SearchConfig& cfg, Journal* journal,
                    const std::function<void(const SearchResult&)>& after_batch = {});

// Points of the grid in its fixed order (index i -> shard i % N).
std::vector<std::vector<double>> grid_points(int dims, int per_dim);

}  // namespace armtwin::experiments::tuning
