// What the tables of the experiment kinds are built from (tables_<kind>.cpp): the runs of a
// point, cells over its seeds, the paper comparisons the notes read, and one builder per kind.
// make_tables (tables.cpp) picks the builder.
#pragma once

#include "experiments/suite/tables.hpp"
#include "experiments/suite/text.hpp"

#include <numbers>
#include <string>
#include <vector>

namespace armtwin::experiments::suite::detail {

inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

inline double deg(double rad) {
  return rad * kRadToDeg;
}

const char* node_name(int n);  // "upper arm", "forearm"

// d wrapped to [-180, 180).
double wrap180(double d);

// Experiment ei's tables before any is added: its index and how it is run and scored.
ExperimentTables tables_of(size_t ei, std::string description);

// The runs of one point of one experiment, in seed order.
std::vector<const SuiteRun*> point_runs(const std::vector<SuiteRun>& runs, size_t e, size_t p);

template <class F>
std::vector<double> collect(const std::vector<const SuiteRun*>& rs, F f) {
  std::vector<double> v;
  for (const auto* r : rs) v.push_back(f(*r));
  return v;
}

// The mean of v; NaN when empty.
double mean_of(const std::vector<double>& v);

// The means of column c's numeric cells, row by row.
std::vector<double> column_means(const Table& t, size_t c);

// A plot series of the cells' means with their stds as error bars (NaN for a text cell).
LinePlot::Series series_of(const std::string& label, const std::string& style,
                           const std::vector<Cell>& cells);

// The error sources the point's scenario models (its seed index 0, the full configuration).
ErrorSources point_sources(const SuiteDefinition& def, size_t ei, size_t p);

// A table cell beside the paper: where it is and ours over the seeds.
PaperComparison comparison(const Table& t, const std::string& row, size_t col, Kind kind,
                           Claim claim, const Cell& ours, double paper,
                           const ErrorSources& sources);

// The facts of the runs the rules read: the node's largest true |pitch| and its quaternion error
// by the method, means over the seeds.
void add_run_facts(PaperComparison& c, const std::vector<const SuiteRun*>& rs, int n, int m,
                   int angle);

// The tables, summary plots and headline of one experiment of each kind; the goniometer's
// warnings go into `notes`.
ExperimentTables static_tables(const SuiteDefinition& def, size_t ei,
                               const std::vector<SuiteRun>& runs);
ExperimentTables rig_tables(const SuiteDefinition& def, size_t ei,
                            const std::vector<SuiteRun>& runs);
ExperimentTables elbow_tables(const SuiteDefinition& def, size_t ei,
                              const std::vector<SuiteRun>& runs);
ExperimentTables goniometer_tables(const SuiteDefinition& def, size_t ei,
                                   const std::vector<SuiteRun>& runs,
                                   std::vector<std::string>& notes);
ExperimentTables tracking_tables(const SuiteDefinition& def, size_t ei,
                                 const std::vector<SuiteRun>& runs);

}  // namespace armtwin::experiments::suite::detail
