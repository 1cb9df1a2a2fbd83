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
  int index = 0;                 // position in the file
};

struct GatesFile {
  std::string path;
  std::vector<Gate> gates;
};

// Throws ScenarioError (file, line, key) on bad input.
GatesFile load_gates(const std::string& path);

struct GateResult {
  Gate gate;
  double value = 0.0;
  bool passed = false;
  double margin = 0.0;  // how far inside the threshold (negative: by how much it failed)
};

struct GatesOptions {
  int jobs = 0;             // scenarios run in parallel (0: every core)
  std::string fusion_file;  // applied to every run (after a gate's own), e.g. a tuned set
  bool quiet = false;
};

// Runs each distinct (scenario, seed, fusion) once, in parallel, and checks every gate. A metric
// missing from metrics.json throws ScenarioError naming the gates file, line and key.
std::vector<GateResult> run_gates(const GatesFile& file, const GatesOptions& opt);

std::string gates_table(const std::vector<GateResult>& results);
bool all_passed(const std::vector<GateResult>& results);

}  // namespace armtwin::experiments::gates
