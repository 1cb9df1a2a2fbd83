#include "experiments/gates/gates.hpp"

#include "experiments/scenario/scenario.hpp"
#include "experiments/tuning/tuner.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <tuple>

namespace armtwin::experiments::gates {
namespace {

int line_of(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

std::string resolve_path(const std::string& p, const std::string& gates_file) {
  if (std::filesystem::exists(p) || std::filesystem::path(p).is_absolute()) return p;
  const auto alt = std::filesystem::path(gates_file).parent_path() / p;
  if (std::filesystem::exists(alt)) return alt.string();
  const auto src = std::filesystem::path(ARMTWIN_SOURCE_DIR) / p;
  if (std::filesystem::exists(src)) return src.string();
  return p;
}

bool compare(double v, const std::string& op, double t) {
  if (op == "<") return v < t;
  if (op == "<=") return v <= t;
  if (op == ">") return v > t;
  return v >= t;
}

}  // namespace

GatesFile load_gates(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  GatesFile gf;
  gf.path = path;
  for (const auto& [k, v] : root)
    if (k.str() != "gate" && k.str() != "defaults")
      throw ScenarioError(path, line_of(v), 0, std::string(k.str()), "unknown key");
  std::string default_fusion;
  if (const auto* t = root["defaults"].as_table()) {
    TableReader r(*t, path, "defaults");
    if (r.has("fusion")) default_fusion = resolve_path(r.string("fusion"), path);
    r.finish();
  }
  const auto* arr = root["gate"].as_array();
  if (!arr || arr->empty()) throw ScenarioError(path, 1, 0, "gate", "no [[gate]] tables");
  for (size_t i = 0; i < arr->size(); ++i) {
    const std::string prefix = "gate[" + std::to_string(i) + "]";
    const auto* t = arr->get(i)->as_table();
    if (!t) throw ScenarioError(path, line_of(*arr->get(i)), 0, prefix, "expected a table");
    TableReader r(*t, path, prefix);
    Gate g;
    g.index = static_cast<int>(i);
    g.line = line_of(*arr->get(i));
    g.scenario_path = resolve_path(r.string("scenario"), path);
    if (!std::filesystem::exists(g.scenario_path))
      r.fail("scenario", "no such file: " + g.scenario_path);
    g.metric = r.string("metric");
    if (g.metric.empty() || g.metric[0] != '/')
      r.fail("metric",
             "expected a JSON pointer into metrics.json, e.g. /nodes/forearm/after/total/rms_deg");
    g.comparison = r.choice("comparison", {"<", "<=", ">", ">="}, "<=");
    g.threshold = r.number("threshold");
    g.abs = r.boolean("abs", false);
    g.why = r.string("why", "");
    g.fusion_file = r.has("fusion") ? resolve_path(r.string("fusion"), path) : default_fusion;
    if (!g.fusion_file.empty() && !std::filesystem::exists(g.fusion_file))
      r.fail("fusion", "no such file: " + g.fusion_file);
    if (r.has("seed")) {
      const int64_t s = r.integer("seed");
      if (s < 0) r.fail("seed", "must not be negative");
      g.seed = static_cast<uint64_t>(s);
    }
    r.finish();
    gf.gates.push_back(g);
  }
  return gf;
}

std::vector<GateResult> run_gates(const GatesFile& file, const GatesOptions& opt) {
  using Key = std::tuple<std::string, int64_t, std::string>;
  std::map<Key, size_t> run_of;
  std::vector<Key> runs;
  for (const auto& g : file.gates) {
    const Key k{g.scenario_path, g.seed ? static_cast<int64_t>(*g.seed) : -1, g.fusion_file};
    if (run_of.emplace(k, runs.size()).second) runs.push_back(k);
  }
  // Validate every scenario and fusion file before spending time on physics.
  std::vector<Scenario> scs;
  std::vector<RunConfig> rcs;
  for (const auto& [path, seed, fusion] : runs) {
    Scenario sc = load_scenario(path);
    if (seed >= 0) {
      if (auto* m = std::get_if<sim::SmoothRandom>(&sc.truth.motion); m && m->seed == sc.seed)
        m->seed = static_cast<uint64_t>(seed);
      sc.seed = static_cast<uint64_t>(seed);
    }
    RunConfig rc = load_run_config(sc);
    rc.system.seed = sc.seed;
    if (!fusion.empty()) tuning::apply_fusion_file(fusion, rc);
    if (!opt.fusion_file.empty()) tuning::apply_fusion_file(opt.fusion_file, rc);
    scs.push_back(std::move(sc));
    rcs.push_back(rc);
  }
  std::vector<nlohmann::json> metrics(runs.size());
  tuning::parallel_for(runs.size(), opt.jobs, [&](size_t i) {
    const RunResult r = run_scenario(scs[i], rcs[i], RunOutputs{});
    metrics[i] = r.to_json();
    if (!opt.quiet) std::fprintf(stderr, "ran %s (%.1f s)\n", scs[i].name.c_str(), r.wall_s);
  });
  std::vector<GateResult> out;
  for (const auto& g : file.gates) {
    const Key k{g.scenario_path, g.seed ? static_cast<int64_t>(*g.seed) : -1, g.fusion_file};
    const auto& j = metrics[run_of.at(k)];
    nlohmann::json::json_pointer ptr;
    try {
      ptr = nlohmann::json::json_pointer(g.metric);
    } catch (const std::exception& e) {
      throw ScenarioError(file.path, g.line, 0, "gate[" + std::to_string(g.index) + "].metric",
                          std::string("bad JSON pointer: ") + e.what());
    }
    if (!j.contains(ptr) || !j.at(ptr).is_number())
      throw ScenarioError(file.path, g.line, 0, "gate[" + std::to_string(g.index) + "].metric",
                          "\"" + g.metric + "\" is not a number in the metrics.json of " +
                              scs[run_of.at(k)].name + " (docs/metrics.md lists the keys)");
    GateResult r;
    r.gate = g;
    r.value = j.at(ptr).get<double>();
    if (g.abs) r.value = std::abs(r.value);
    r.passed = std::isfinite(r.value) && compare(r.value, g.comparison, g.threshold);
    r.margin = g.comparison[0] == '<' ? g.threshold - r.value : r.value - g.threshold;
    out.push_back(r);
  }
  return out;
}

std::string gates_table(const std::vector<GateResult>& results) {
  std::string s;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-6s %-22s %-48s %12s %-14s %12s\n", "result", "scenario",
                "metric", "value", "test", "margin");
  s += buf;
  int failed = 0;
  for (const auto& r : results) {
    std::string name = std::filesystem::path(r.gate.scenario_path).stem().string();
    if (r.gate.seed) {
      name += '#';
      name += std::to_string(*r.gate.seed);
    }
    char test[40];
    std::snprintf(test, sizeof test, "%s%s %.6g", r.gate.abs ? "|x| " : "",
                  r.gate.comparison.c_str(), r.gate.threshold);
    std::snprintf(buf, sizeof buf, "%-6s %-22s %-48s %12.6g %-14s %+12.6g\n",
                  r.passed ? "PASS" : "FAIL", name.c_str(), r.gate.metric.c_str(), r.value, test,
                  r.margin);
    s += buf;
    if (!r.passed) {
      ++failed;
      if (!r.gate.why.empty()) s += "       ^ " + r.gate.why + "\n";
    }
  }
  std::snprintf(buf, sizeof buf, "%zu gates: %zu passed, %d failed\n", results.size(),
                results.size() - static_cast<size_t>(failed), failed);
  s += buf;
  return s;
}

bool all_passed(const std::vector<GateResult>& results) {
  for (const auto& r : results)
    if (!r.passed) return false;
  return true;
}

}  // namespace armtwin::experiments::gates
