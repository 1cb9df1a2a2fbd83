#include "experiments/gates/gate_reports.hpp"

#include "experiments/scenario/scenario.hpp"
#include "sim/io/text_io.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <utility>

namespace armtwin::experiments::gates {
namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// "<= 0.5" or "|x| <= 0.5": the gate's test as the table prints it.
std::string test_of(const Gate& g) {
  return std::string(g.abs ? "|x| " : "") + g.comparison + " " + fmt("%.6g", g.threshold);
}

// Shortest round-trip form: read back, it is the same double.
std::string exact(double v) {
  if (std::isnan(v)) return "nan";
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, v == 0.0 ? 0.0 : v);
  return std::string(b, r.ptr);
}

void collect(const nlohmann::json& j, const std::string& pointer, const std::string& scenario,
             std::vector<BaselineRow>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (pointer.empty() && k == "wall_s") continue;
      // JSON pointer escaping of '~' and '/' in a key.
      std::string key;
      for (char c : k) key += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
      collect(v, pointer + "/" + key, scenario, out);
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      collect(j[i], pointer + "/" + std::to_string(i), scenario, out);
  } else if (j.is_number()) {
    out.push_back({scenario, pointer, j.get<double>(), std::nullopt, 0});
  } else if (j.is_boolean()) {
    out.push_back({scenario, pointer, j.get<bool>() ? 1.0 : 0.0, std::nullopt, 0});
  } else if (j.is_null()) {
    out.push_back({scenario, pointer, std::nan(""), std::nullopt, 0});
  }
}

bool parse_double(const std::string& s, double& v) {
  if (s == "nan") {
    v = std::nan("");
    return true;
  }
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::string junit_xml(const std::string& suite_name, const std::vector<GateResult>& results) {
  int failures = 0;
  double time_s = 0.0;
  for (const auto& r : results) {
    failures += r.passed ? 0 : 1;
    time_s += r.time_s;
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuite name=\"" + sim::io::markup_escaped(suite_name) + "\" tests=\"" +
       std::to_string(results.size()) + "\" failures=\"" + std::to_string(failures) +
       "\" errors=\"0\" skipped=\"0\" time=\"" + fmt("%.3f", time_s) + "\">\n";
  for (const auto& r : results) {
    const std::string name = r.gate.metric + " " + test_of(r.gate);
    x += "  <testcase classname=\"" + sim::io::markup_escaped(r.run_label) + "\" name=\"" + sim::io::markup_escaped(name) +
         "\" time=\"" + fmt("%.3f", r.time_s) + "\"";
    if (r.passed) {
      x += "/>\n";
      continue;
    }
    std::string message = "value " + fmt("%.6g", r.value) + ", test " + test_of(r.gate) +
                          ", margin " + fmt("%+.6g", r.margin);
    if (!r.run_failure.empty()) message += "; the run failed: " + r.run_failure;
    if (!r.gate.why.empty()) message += "; " + r.gate.why;
    x += ">\n    <failure type=\"gate\" message=\"" + sim::io::markup_escaped(message) + "\">" +
         sim::io::markup_escaped(message) + "</failure>\n  </testcase>\n";
  }
  x += "</testsuite>\n";
  return x;
}

nlohmann::json gates_json(const std::vector<GateResult>& results) {
  nlohmann::json j;
  j["gates"] = nlohmann::json::array();
  int failed = 0;
  for (const auto& r : results) {
    failed += r.passed ? 0 : 1;
    j["gates"].push_back({{"scenario", r.run_label},
                          {"metric", r.gate.metric},
                          {"value", r.value},
                          {"comparison", r.gate.comparison},
                          {"threshold", r.gate.threshold},
                          {"abs", r.gate.abs},
                          {"passed", r.passed},
                          {"margin", r.margin},
                          {"why", r.gate.why},
                          {"run_failure", r.run_failure}});
  }
  j["passed"] = static_cast<int>(results.size()) - failed;
  j["failed"] = failed;
  return j;
}

std::vector<BaselineRow> baseline_rows(const std::vector<RunMetrics>& runs) {
  std::vector<BaselineRow> out;
  for (const auto& r : runs) collect(r.metrics, "", r.label, out);
  return out;
}

std::vector<BaselineRow> load_baseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path, 0, 0, "", "cannot open the baseline file");
  std::vector<BaselineRow> rows;
  std::map<std::pair<std::string, std::string>, int> seen;
  std::string line;
  int n = 0;
  bool header = false;
  const char* kHeader = "scenario,metric,value,tolerance";
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != kHeader)
        throw ScenarioError(path, n, 1, "", "expected the header \"" + std::string(kHeader) +
                                                "\", not \"" + line + "\"");
      header = true;
      continue;
    }
    const std::vector<std::string> c = sim::io::split_csv(line);
    if (c.size() != 4)
      throw ScenarioError(path, n, 1, "", "expected 4 columns (scenario,metric,value,tolerance), "
                                          "found " + std::to_string(c.size()));
    BaselineRow r;
    r.scenario = c[0];
    r.metric = c[1];
    r.line = n;
    const int value_col = static_cast<int>(c[0].size() + c[1].size()) + 3;
    if (r.scenario.empty()) throw ScenarioError(path, n, 1, "scenario", "empty");
    if (r.metric.empty() || r.metric[0] != '/')
      throw ScenarioError(path, n, static_cast<int>(c[0].size()) + 2, "metric",
                          "expected a JSON pointer (/nodes/...), not \"" + r.metric + "\"");
    if (!parse_double(c[2], r.value))
      throw ScenarioError(path, n, value_col, "value", "not a number: \"" + c[2] + "\"");
    if (!c[3].empty()) {
      double t = 0.0;
      if (!parse_double(c[3], t) || !(t >= 0.0) || !std::isfinite(t))
        throw ScenarioError(path, n, value_col + static_cast<int>(c[2].size()) + 1, "tolerance",
                            "expected a finite number >= 0 or nothing, not \"" + c[3] + "\"");
      r.tolerance = t;
    }
    if (const auto [it, fresh] = seen.emplace(std::make_pair(r.scenario, r.metric), n); !fresh)
      throw ScenarioError(path, n, 1, "", r.scenario + " " + r.metric + " is already on line " +
                                              std::to_string(it->second));
    rows.push_back(r);
  }
  if (!header) throw ScenarioError(path, n, 0, "", "no header \"" + std::string(kHeader) + "\"");
  return rows;
}

std::string baseline_csv(const std::string& gates_path, const std::vector<BaselineRow>& now,
                         const std::vector<BaselineRow>& previous) {
  std::map<std::pair<std::string, std::string>, std::optional<double>> tol;
  for (const auto& r : previous) tol[{r.scenario, r.metric}] = r.tolerance;
  std::string s = "# armtwin gates baseline of " + gates_path +
                  ": every metric of the gated runs (armtwin gates --baseline, docs/gates.md).\n"
                  "# Written by --update-baseline; an empty tolerance is the relative " +
                  exact(kBaselineRelativeTolerance) + " (--baseline-tolerance).\n";
  s += "scenario,metric,value,tolerance\n";
  for (const auto& r : now) {
    const auto it = tol.find({r.scenario, r.metric});
    const std::optional<double> t = it != tol.end() ? it->second : r.tolerance;
    s += r.scenario + "," + r.metric + "," + exact(r.value) + "," + (t ? exact(*t) : "") + "\n";
  }
  return s;
}

std::vector<BaselineChange> compare_baseline(const std::vector<BaselineRow>& baseline,
                                             const std::vector<BaselineRow>& now,
                                             double relative_tolerance) {
  std::map<std::pair<std::string, std::string>, const BaselineRow*> now_of;
  for (const auto& r : now) now_of[{r.scenario, r.metric}] = &r;
  std::map<std::pair<std::string, std::string>, bool> in_baseline;
  std::vector<BaselineChange> out;
  for (const auto& b : baseline) {
    in_baseline[{b.scenario, b.metric}] = true;
    const auto it = now_of.find({b.scenario, b.metric});
    if (it == now_of.end()) {
      out.push_back({b.scenario, b.metric, b.value, std::nullopt, 0.0});
      continue;
    }
    const double v = it->second->value;
    const double allowed =
        b.tolerance ? *b.tolerance
                    : relative_tolerance * std::max(std::abs(b.value), std::abs(v));
    const bool same = (std::isnan(b.value) && std::isnan(v)) ||
                      (!std::isnan(b.value) && !std::isnan(v) &&
                       (b.value == v || std::abs(v - b.value) <= allowed));
    if (!same) out.push_back({b.scenario, b.metric, b.value, v, allowed});
  }
  for (const auto& r : now)
    if (!in_baseline.count({r.scenario, r.metric}))
      out.push_back({r.scenario, r.metric, std::nullopt, r.value, 0.0});
  return out;
}

std::string baseline_changes_text(const std::vector<BaselineChange>& changes) {
  std::string s;
  for (const auto& c : changes) {
    s += c.scenario + " " + c.metric + ": ";
    if (!c.was) {
      s += "new, " + exact(*c.now) + "\n";
    } else if (!c.now) {
      s += exact(*c.was) + " -> gone\n";
    } else {
      s += exact(*c.was) + " -> " + exact(*c.now);
      if (!std::isnan(*c.was) && !std::isnan(*c.now))
        s += " (" + fmt("%+.3g", *c.now - *c.was) + ", tolerance " + fmt("%.3g", c.allowed) + ")";
      s += "\n";
    }
  }
  s += std::to_string(changes.size()) + (changes.size() == 1 ? " change" : " changes") +
       " against the baseline\n";
  return s;
}

}  // namespace armtwin::experiments::gates
