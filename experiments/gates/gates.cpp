#include "experiments/gates/gates.hpp"

#include "experiments/runner/parallel.hpp"
#include "experiments/runner/run_config.hpp"
#include "experiments/scenario/scenario.hpp"
#include "sim/io/data_dir.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <tuple>

namespace armtwin::experiments::gates {
namespace {

bool compare(double v, const std::string& op, double t) {
  if (op == "<") return v < t;
  if (op == "<=") return v <= t;
  if (op == ">") return v > t;
  return v >= t;
}

}  // namespace

GatesFile load_gates(const std::string& path) {
  const toml::table root_table = parse_toml_file(path);
  TableReader root(root_table, path, "");
  root.only({"gate", "defaults"});
  GatesFile gf;
  gf.path = path;
  std::string default_fusion;
  if (auto d = root.sub("defaults")) {
    default_fusion = d->path("fusion", "");
    d->finish();
  }
  const auto* arr = root_table["gate"].as_array();
  if (!arr || arr->empty()) throw ScenarioError(path, 1, 0, "gate", "no [[gate]] tables");
  for (TableReader& r : root.tables("gate")) {
    Gate g;
    g.index = static_cast<int>(gf.gates.size());
    g.line = r.line();
    g.scenario_path = r.path("scenario");
    if (!sim::io::path_exists(g.scenario_path))
      r.fail("scenario", "no such file: " + g.scenario_path);
    g.metric = r.string("metric");
    if (g.metric.empty() || g.metric[0] != '/')
      r.fail("metric",
             "expected a JSON pointer into metrics.json, e.g. /nodes/forearm/after/total/rms_deg");
    g.metric_line = r.line("metric");
    g.metric_column = r.column("metric");
    try {
      (void)nlohmann::json::json_pointer(g.metric);
    } catch (const std::exception& e) {
      r.fail("metric", std::string("not a JSON pointer: ") + e.what());
    }
    g.comparison = r.choice("comparison", {"<", "<=", ">", ">="}, "<=");
    g.threshold = r.number("threshold");
    // nan fails every value and inf passes every value: neither is a gate.
    if (!std::isfinite(g.threshold)) r.fail("threshold", "must be a finite number");
    g.abs = r.boolean("abs", false);
    g.why = r.string("why", "");
    g.fusion_file = r.path("fusion", default_fusion);
    if (!g.fusion_file.empty() && !sim::io::path_exists(g.fusion_file))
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

nlohmann::json metrics_schema(const Scenario& sc) {
  RunResult r;
  r.name = sc.name;
  r.joints_scored = sc.truth.scene == sim::SceneKind::kArm;
  if (sc.truth.scene == sim::SceneKind::kRig) {
    r.rig_axis = static_cast<int>(sc.truth.rig.axis);
    r.rig_moves.resize(1);
  }
  r.worn = sc.wear.has_value();
  return r.to_json();
}

std::string check_metric_pointer(const nlohmann::json& schema, const std::string& pointer) {
  nlohmann::json::json_pointer ptr;
  try {
    ptr = nlohmann::json::json_pointer(pointer);
  } catch (const std::exception& e) {
    return std::string("not a JSON pointer: ") + e.what();
  }
  // Only in some runs: said with the error, so a gate on the wrong kind of scenario is clear.
  auto only_in = [](const std::string& key) -> std::string {
    if (key == "rig") return " (/rig is written by rig scenarios only)";
    if (key == "joints") return " (/joints is written by arm scenarios only)";
    if (key == "wear") return " (/wear is written by scenarios with [wear] only)";
    return "";
  };
  const nlohmann::json* at = &schema;
  std::string path;
  std::vector<std::string> tokens;
  for (nlohmann::json::json_pointer p = ptr; !p.empty(); p = p.parent_pointer())
    tokens.insert(tokens.begin(), p.back());
  for (const std::string& t : tokens) {
    const std::string here = path.empty() ? "/" : path;
    // An empty table is filled from the run's own lists (counters by name): left to the check
    // after the run.
    if (at->is_object() && at->empty()) return "";
    if (at->is_object()) {
      if (!at->contains(t)) {
        std::string keys;
        for (const auto& [k, v] : at->items()) keys += (keys.empty() ? "" : ", ") + k;
        return "no '" + t + "' under " + here + " (its keys: " + keys + ")" + only_in(t);
      }
      at = &(*at)[t];
    } else if (at->is_array()) {
      const bool index = !t.empty() && t.find_first_not_of("0123456789") == std::string::npos;
      if (!index) return "'" + t + "' under " + here + " is not an array index (0, 1, ...)";
      if (at->empty()) return here + " is an empty array";
      at = &(*at)[0];
    } else {
      return here + " is a single value; nothing lies under it";
    }
    path += "/" + t;
  }
  if (!at->is_number())
    return path + " is " +
           (at->is_object() ? "a table of " + std::to_string(at->size()) + " keys; name one of them"
                            : std::string("not a number (") + at->type_name() + ")");
  return "";
}

namespace {

std::string run_label(const std::string& scenario_path, int64_t seed, const std::string& fusion) {
  std::string s = std::filesystem::path(scenario_path).stem().string();
  if (seed >= 0) s += "#" + std::to_string(seed);
  if (!fusion.empty()) s += "+" + std::filesystem::path(fusion).stem().string();
  return s;
}

}  // namespace

std::vector<GateResult> run_gates(const GatesFile& file, const GatesOptions& opt,
                                  std::vector<RunMetrics>* runs_out) {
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
    if (!fusion.empty()) apply_fusion_file(fusion, rc);
    if (!opt.fusion_file.empty()) apply_fusion_file(opt.fusion_file, rc);
    scs.push_back(std::move(sc));
    rcs.push_back(rc);
  }
  // Every metric against the keys its run can write, before spending time on physics.
  std::vector<nlohmann::json> schemas;
  for (const auto& sc : scs) schemas.push_back(metrics_schema(sc));
  for (const auto& g : file.gates) {
    const Key k{g.scenario_path, g.seed ? static_cast<int64_t>(*g.seed) : -1, g.fusion_file};
    const std::string why = check_metric_pointer(schemas[run_of.at(k)], g.metric);
    if (!why.empty())
      throw ScenarioError(
          file.path, g.metric_line, g.metric_column, "gate[" + std::to_string(g.index) + "].metric",
          "\"" + g.metric + "\": " + why + ", in the metrics.json of " + scs[run_of.at(k)].name +
              " (checked before any run; docs/metrics.md lists the keys)");
  }
  std::vector<nlohmann::json> metrics(runs.size());
  std::vector<double> wall_s(runs.size(), 0.0);
  std::vector<int> gates_on(runs.size(), 0);
  for (const auto& g : file.gates)
    ++gates_on[run_of.at(
        Key{g.scenario_path, g.seed ? static_cast<int64_t>(*g.seed) : -1, g.fusion_file})];
  parallel_for(runs.size(), opt.jobs, [&](size_t i) {
    const RunResult r = run_scenario(scs[i], rcs[i], RunOutputs{});
    metrics[i] = r.to_json();
    wall_s[i] = r.wall_s;
    if (!opt.quiet) std::fprintf(stderr, "ran %s (%.1f s)\n", scs[i].name.c_str(), r.wall_s);
  });
  if (runs_out) {
    runs_out->clear();
    for (size_t i = 0; i < runs.size(); ++i) {
      const auto& [path, seed, fusion] = runs[i];
      runs_out->push_back({run_label(path, seed, fusion), metrics[i], wall_s[i]});
    }
  }
  std::vector<GateResult> out;
  for (const auto& g : file.gates) {
    const Key k{g.scenario_path, g.seed ? static_cast<int64_t>(*g.seed) : -1, g.fusion_file};
    const auto& j = metrics[run_of.at(k)];
    const nlohmann::json::json_pointer ptr(g.metric);
    if (!j.contains(ptr) || !j.at(ptr).is_number())
      throw ScenarioError(file.path, g.metric_line, g.metric_column,
                          "gate[" + std::to_string(g.index) + "].metric",
                          "\"" + g.metric + "\" is not a number in the metrics.json of " +
                              scs[run_of.at(k)].name + " (docs/metrics.md lists the keys)");
    GateResult r;
    r.gate = g;
    const size_t run = run_of.at(k);
    r.run_label = run_label(std::get<0>(runs[run]), std::get<1>(runs[run]), std::get<2>(runs[run]));
    r.time_s = wall_s[run] / gates_on[run];
    r.value = j.at(ptr).get<double>();
    if (g.abs) r.value = std::abs(r.value);
    if (const auto f = j.find("failures"); f != j.end() && f->is_array() && !f->empty())
      r.run_failure = f->front().get<std::string>();
    r.passed = r.run_failure.empty() && std::isfinite(r.value) &&
               compare(r.value, g.comparison, g.threshold);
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
      if (!r.run_failure.empty()) s += "       ^ the run failed: " + r.run_failure + "\n";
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
