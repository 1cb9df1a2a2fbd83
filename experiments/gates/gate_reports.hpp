// What `armtwin gates` writes besides its table (docs/gates.md): a JUnit XML report for CI test
// views, the results as JSON, and a baseline of every metric of the gated runs that shows each
// change in the numbers, not only those that cross a threshold.
#pragma once

#include "experiments/gates/gates.hpp"

#include <optional>
#include <string>
#include <vector>

namespace armtwin::experiments::gates {

// One <testsuite> named `suite_name` (the gates file's stem) with one <testcase> per gate:
// classname = the gate's run (RunResult label), name = "<metric> <test>", time = the gate's
// share of its run's wall time [s]; a failed gate carries <failure message="..."> with the value,
// the test, the margin and the gate's `why`.
std::string junit_xml(const std::string& suite_name, const std::vector<GateResult>& results);

// The results as JSON: {"gates": [{scenario, metric, value, comparison, threshold, abs, passed,
// margin, why, run_failure}], "passed", "failed"}.
nlohmann::json gates_json(const std::vector<GateResult>& results);

// --- Baseline: scenario,metric,value,tolerance rows (CSV with a header; '#' lines are comments).
struct BaselineRow {
  std::string scenario;              // RunMetrics::label
  std::string metric;                // JSON pointer into the run's metrics.json
  double value = 0.0;                // NaN where metrics.json has null
  std::optional<double> tolerance;   // absolute; empty: the global relative tolerance
  int line = 0;                      // in the file (0: not read from one)
};

// The default global tolerance, relative: |new - old| <= tol * max(|old|, |new|). The values are
// written in shortest round-trip form, so a value read back is the double that was written, and
// the runs are byte-for-byte deterministic: on the same build any difference is a change. 1e-9
// leaves room only for a double's last bits (sums in another order, another libm), far below
// the float32 resolution of the filters (6e-8), so any change in the fusion shows.
inline constexpr double kBaselineRelativeTolerance = 1e-9;

// Every number of every run's metrics.json (booleans as 0/1, null as NaN), in the runs' order and
// metrics.json's key order, except wall_s (the host's time, not a result).
std::vector<BaselineRow> baseline_rows(const std::vector<RunMetrics>& runs);

// Reads a baseline; throws ScenarioError naming the file, line and column on a malformed row, an
// unknown header, a value that is not a number or a duplicate (scenario, metric).
std::vector<BaselineRow> load_baseline(const std::string& path);

// The file --update-baseline writes: a comment naming the gates file, the header, `now`'s rows.
// A row keeps its tolerance from `previous` (the same scenario and metric), so tolerances set by
// hand survive an update.
std::string baseline_csv(const std::string& gates_path, const std::vector<BaselineRow>& now,
                         const std::vector<BaselineRow>& previous);

struct BaselineChange {
  std::string scenario, metric;
  std::optional<double> was, now;  // empty: not in the baseline / not in the runs any more
  double allowed = 0.0;            // the tolerance it exceeded (absolute)
};

// Each metric whose value moved beyond its tolerance, and each one in only one of the two, in
// the baseline's order, then the new ones. NaN equals NaN.
std::vector<BaselineChange> compare_baseline(const std::vector<BaselineRow>& baseline,
                                             const std::vector<BaselineRow>& now,
                                             double relative_tolerance);

// "scenario metric: was -> now (delta)" per change, and a last line counting them.
std::string baseline_changes_text(const std::vector<BaselineChange>& changes);

}  // namespace armtwin::experiments::gates
