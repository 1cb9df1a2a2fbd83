// Accuracy gates: a file lists scenario, metric (a JSON pointer into the run's metrics.json) and
// threshold; running them gives a table of what passed and failed and by how much. Exit codes
// (armtwin gates): 0 all passed, 1 a gate failed, 2 bad input. docs/gates.md.
#pragma once

#include "experiments/runner/runner.hpp"

#include <optional>
#include <string>
#include <vector>

namespace armtwin::experiments::gates {

struct Gate {
  std::string scenario_path;
  std::string metric;             // JSON pointer, e.g. /nodes/forearm/after/total/rms_deg
  std::string comparison = "<=";  // value <op> threshold: <, <=, >, >=
  double threshold = 0.0;
  bool abs = false;              // compare |value| (e.g. a drift of either sign)
  std::string why;               // what the gate protects (printed on failure)
  std::string fusion_file;       // optional [fusion] file applied to the run
  std::optional<uint64_t> seed;  // optional seed override
  int line = 0;                  // where it is defined
  int metric_line = 0, metric_column = 0;  // where its metric is
  int index = 0;                           // position in the file
};

struct GatesFile {
  std::string path;
  std::vector<Gate> gates;
};

// Throws ScenarioError (file, line, key) on bad input: among others a threshold that is not a
// finite number (nan fails and inf passes every value) and a metric that is not a JSON pointer.
GatesFile load_gates(const std::string& path);

// Every key a run of `sc` can write to metrics.json, with a number (or a string, array, bool)
// where the run writes one: the runner's own RunResult::to_json with the parts that depend on
// the scenario switched on as the run switches them (joints on the arm, the rig's moves on the
// rig, one move standing for all, the misalignments with [wear]).
nlohmann::json metrics_schema(const Scenario& sc);

// Empty if `pointer` names a number in `schema` (array indices match its first element) or
// leads into a table the schema has empty (one the run fills from its own lists, such as the
// nodes' counters by name, checked after the run); else why not, naming the first token that
// does not match and the keys that would.
std::string check_metric_pointer(const nlohmann::json& schema, const std::string& pointer);

struct GateResult {
  Gate gate;
  std::string run_label;  // the run the gate reads (RunMetrics::label)
  double time_s = 0.0;    // its run's wall time shared among the gates on that run
  double value = 0.0;
  bool passed = false;
  double margin = 0.0;  // how far inside the threshold (negative: by how much it failed)
  // Why the scenario's run failed (metrics.json "failures"), empty if it did not: such a gate
  // fails whatever its value, since errors over no estimate read as perfect.
  std::string run_failure;
};

struct GatesOptions {
  int jobs = 0;             // scenarios run in parallel (0: every core)
  std::string fusion_file;  // applied to every run (after a gate's own), e.g. a tuned set
  bool quiet = false;
};

// One distinct run of a gates file and the whole of its metrics.json.
struct RunMetrics {
  // The scenario file's stem, "#<seed>" with a gate's seed, "+<fusion file's stem>" with a
  // gate's own fusion file: the scenario column of the gates table and of a baseline.
  std::string label;
  nlohmann::json metrics;
  double wall_s = 0.0;
};

// Runs each distinct (scenario, seed, fusion) once, in parallel, and checks every gate. Before any
// run, each metric is checked against metrics_schema of its scenario; a metric still missing from
// the run's metrics.json (a move index beyond the run's moves) throws after the runs. Both throw
// ScenarioError naming the gates file, line and key. `runs`, if given, receives every run's
// metrics in the order of the runs' first gates.
std::vector<GateResult> run_gates(const GatesFile& file, const GatesOptions& opt,
                                  std::vector<RunMetrics>* runs = nullptr);

std::string gates_table(const std::vector<GateResult>& results);
bool all_passed(const std::vector<GateResult>& results);

}  // namespace armtwin::experiments::gates
