#include "experiments/tuning/tune_definition.hpp"

#include "experiments/scenario/scenario.hpp"
#include "experiments/tuning/log_streams.hpp"
#include "firmware/tools/fusion_file.hpp"
#include "sim/io/toml_reader.hpp"
#include "sim/io/data_dir.hpp"
#include "sim/io/text_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace armtwin::experiments::tuning {

using firmware::tools::read_algorithm;
TuneDefinition load_tune_definition(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  TuneDefinition def;
  def.path = path;
  def.name = std::filesystem::path(path).stem().string();
  TableReader(root, path, "").only({"tune", "objective", "search", "param", "train", "held_out"});
  int algorithm_line = 1;
  if (const auto* t = root["tune"].as_table()) {
    TableReader r(*t, path, "tune");
    def.name = r.string("name", def.name);
    def.search.seed = static_cast<uint64_t>(r.integer("seed", 1));
    def.sensitivity_points = static_cast<int>(r.integer("sensitivity_points", 11));
    def.sensitivity_span = r.number("sensitivity_span", 0.2);
    if (def.sensitivity_points < 3) r.fail("sensitivity_points", "must be at least 3");
    if (r.has("algorithm")) algorithm_line = r.line("algorithm");
    def.algorithm = read_algorithm(r, "algorithm", def.algorithm);
    r.finish();
  }
  if (const auto* t = root["objective"].as_table()) {
    TableReader r(*t, path, "objective");
    auto& o = def.objective;
    o.method = r.choice("method", {"before", "after"}, "after") == "before" ? kBefore : kAfter;
    o.w_total_rms = r.number("total_rms", 1.0);
    o.w_heading_rms = r.number("heading_rms", 0.0);
    o.w_inclination_rms = r.number("inclination_rms", 0.0);
    o.w_worst = r.number("worst", 0.0);
    o.score_every = static_cast<int>(r.integer("score_every", 1));
    if (o.score_every < 1) r.fail("score_every", "must be at least 1");
    for (const char* k : {"total_rms", "heading_rms", "inclination_rms", "worst"})
      if (r.number(k, 0.0) < 0) r.fail(k, "weights must not be negative");
    const auto nodes = r.strings("nodes", std::vector<std::string>{"upper_arm", "forearm"});
    o.node[0] = o.node[1] = false;
    for (const auto& n : nodes) {
      if (n == "upper_arm")
        o.node[0] = true;
      else if (n == "forearm")
        o.node[1] = true;
      else
        r.fail("nodes", "\"" + n + "\" is not upper_arm or forearm");
    }
    if (!o.node[0] && !o.node[1]) r.fail("nodes", "no node selected");
    r.finish();
  }
  if (const auto* t = root["search"].as_table()) {
    TableReader r(*t, path, "search");
    auto& s = def.search;
    s.grid = static_cast<int>(r.integer("grid", s.grid));
    s.max_evals = static_cast<int>(r.integer("max_evals", s.max_evals));
    s.step = r.number("step", s.step);
    s.f_tol = r.number("f_tol", s.f_tol);
    s.x_tol = r.number("x_tol", s.x_tol);
    if (s.grid < 0 || s.grid > 50) r.fail("grid", "points per dimension must be in 0..50");
    if (s.max_evals < 0) r.fail("max_evals", "must not be negative");
    if (!(s.step > 0 && s.step <= 0.5)) r.fail("step", "must be in (0, 0.5]");
    r.finish();
  }
  const auto* params = root["param"].as_array();
  if (!params || params->empty())
    throw ScenarioError(path, 1, 0, "param", "at least one [[param]] table is required");
  for (size_t i = 0; i < params->size(); ++i) {
    const auto* t = params->get(i)->as_table();
    const std::string prefix = "param[" + std::to_string(i) + "]";
    if (!t)
      throw ScenarioError(path, sim::io::line_of(*params->get(i)), 0, prefix, "expected a table");
    TableReader r(*t, path, prefix);
    ParamSpec p;
    p.key = r.string("key");
    // The tuned filter's keys: the Mahony-EKF's (its Mahony alone takes them too), or
    // Madgwick's and VQF's own.
    const bool mahony_family = def.algorithm == fusion::Algorithm::kMahonyEkf ||
                               def.algorithm == fusion::Algorithm::kMahony;
    if (mahony_family && !is_param_key(p.key))
      r.fail("key", "\"" + p.key +
                        "\" is not a numeric [fusion] key (docs/fusion.md: e.g. kp, ki, "
                        "mag_gain_ratio, accel_rejection_angle, ekf_q and ekf_r0 optionally "
                        ".roll/.pitch/.yaw)");
    const firmware::tools::FilterKey* filter_key = firmware::tools::find_filter_key(p.key);
    if (!mahony_family && !(is_filter_param_key(p.key) && filter_key->algorithm == def.algorithm)) {
      std::string keys;
      for (const auto& k : firmware::tools::filter_keys())
        if (k.algorithm == def.algorithm && k.kind != firmware::tools::FusionKey::Kind::kFlag)
          keys += std::string(keys.empty() ? "" : ", ") + k.name;
      r.fail("key", "\"" + p.key + "\" is not a numeric key of " +
                        fusion::algorithmName(def.algorithm) + " (" + keys + "; docs/fusion.md)");
    }
    p.min = r.number("min");
    p.max = r.number("max");
    if (!std::isfinite(p.min)) r.fail("min", "must be a finite number");
    if (!std::isfinite(p.max)) r.fail("max", "must be a finite number");
    p.log = r.boolean("log", false);
    if (!(p.max > p.min)) r.fail("max", "must be greater than min");
    if (p.log && !(p.min > 0)) r.fail("min", "a log-scaled parameter needs min > 0");
    if (p.min < 0) r.fail("min", "fusion gains and covariances are not negative");
    if (r.has("initial")) {
      p.initial = r.number("initial");
      p.has_initial = true;
      if (p.initial < p.min || p.initial > p.max) r.fail("initial", "outside [min, max]");
    }
    for (const auto& q : def.params)
      if (q.key == p.key) r.fail("key", "\"" + p.key + "\" is listed twice");
    r.finish();
    def.params.push_back(p);
  }
  auto refs = [&](const char* key, std::vector<StreamRef>& out, std::vector<LogRef>& logs) {
    const auto* arr = root[key].as_array();
    if (!arr) return;
    for (size_t i = 0; i < arr->size(); ++i) {
      const std::string prefix = std::string(key) + "[" + std::to_string(i) + "]";
      const auto* t = arr->get(i)->as_table();
      if (!t)
        throw ScenarioError(path, sim::io::line_of(*arr->get(i)), 0, prefix, "expected a table");
      TableReader r(*t, path, prefix);
      const int sources = (t->contains("scenario") ? 1 : 0) + (t->contains("log") ? 1 : 0) +
                          (t->contains("trial") ? 1 : 0);
      if (sources == 0)
        throw ScenarioError(path, sim::io::line_of(*t), 0, prefix,
                            "an entry names a scenario, a log or a shipped trial");
      if (sources > 1) {
        const char* second = t->contains("scenario") && t->contains("log") ? "log" : "trial";
        r.fail(second, "an entry names one of scenario, log and trial, not several");
      }
      if (!t->contains("scenario")) {
        r.only({"log", "trial", "format", "weight"});
        LogRef lr;
        if (t->contains("log")) {
          lr.path = r.path("log");
          if (std::error_code ec; !std::filesystem::is_regular_file(lr.path, ec)) r.fail("log", "no such file: " + lr.path);
          if (t->contains("format")) {
            lr.format_path = r.path("format");
            if (std::error_code ec; !std::filesystem::is_regular_file(lr.format_path, ec))
              r.fail("format", "no such file: " + lr.format_path);
          }
        } else {
          if (t->contains("format"))
            r.fail("format", "a shipped trial is in BROAD's layout; name a log to give a format");
          try {
            lr.path = find_trial(r.string("trial"));
          } catch (const std::exception& e) {
            r.fail("trial", e.what());
          }
        }
        lr.weight = r.number("weight", 1.0);
        if (!(lr.weight > 0.0) || !std::isfinite(lr.weight))
          r.fail("weight", "must be a finite number > 0");
        lr.name = std::filesystem::path(lr.path).stem().string();
        r.finish();
        logs.push_back(lr);
        continue;
      }
      r.only({"scenario", "seeds"});
      const std::string sc = r.path("scenario");
      if (!sim::io::path_exists(sc)) r.fail("scenario", "no such file: " + sc);
      std::vector<uint64_t> seeds;
      if (const auto* node = t->get("seeds")) {
        const auto* a = node->as_array();
        if (!a || a->empty()) r.fail("seeds", "expected a non-empty array of integers");
        for (const auto& e : *a) {
          if (!e.is_integer() || e.as_integer()->get() < 0)
            r.fail("seeds", "expected non-negative integers");
          seeds.push_back(static_cast<uint64_t>(e.as_integer()->get()));
        }
      }
      if (seeds.empty()) out.push_back({sc, 0, false});
      for (uint64_t s : seeds) out.push_back({sc, s, true});
    }
  };
  refs("train", def.train, def.train_logs);
  refs("held_out", def.held_out, def.held_out_logs);
  if (def.train.empty() && def.train_logs.empty())
    throw ScenarioError(path, 1, 0, "train", "at least one [[train]] scenario or log is required");
  if (def.algorithm != fusion::Algorithm::kMahonyEkf &&
      (!def.train.empty() || !def.held_out.empty()))
    throw ScenarioError(path, algorithm_line, 0, "tune.algorithm",
                        std::string(fusion::algorithmName(def.algorithm)) +
                            " is tuned on logs only: simulated streams replay the Mahony-EKF");
  def.search.start_u.clear();
  for (const auto& p : def.params)
    def.search.start_u.push_back(p.has_initial ? to_unit(p, p.initial) : 0.5);
  return def;
}

bool tunes_only_ekf(const TuneDefinition& def) {
  return tunes_only_ekf(def.params);
}

uint64_t fnv1a(std::string_view text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

uint64_t file_fnv1a(const std::string& path) {
  return fnv1a(sim::io::read_whole_file(path).value_or(""));
}

std::string journal_fingerprint(const TuneDefinition& def) {
  std::string c = std::string("algorithm ") + fusion::algorithmName(def.algorithm) + "\n";
  for (const ParamSpec& p : def.params)
    c += "param " + p.key + " " + hex_float(p.min) + " " + hex_float(p.max) +
         (p.log ? " log" : "") + "\n";
  const ObjectiveSpec& o = def.objective;
  c += "objective " + std::to_string(static_cast<int>(o.method)) + " " + std::to_string(o.node[0]) +
       std::to_string(o.node[1]) + " " + hex_float(o.w_total_rms) + " " +
       hex_float(o.w_heading_rms) + " " + hex_float(o.w_inclination_rms) + " " +
       hex_float(o.w_worst) + " " + std::to_string(o.score_every) + "\n";
  for (const auto* set : {&def.train, &def.held_out}) {
    c += "set\n";
    for (const StreamRef& r : *set)
      c += "scenario " + std::to_string(file_fnv1a(r.scenario_path)) + " " +
           (r.seed_given ? std::to_string(r.seed) : std::string("own")) + "\n";
  }
  for (const auto* set : {&def.train_logs, &def.held_out_logs}) {
    c += "logs\n";
    for (const LogRef& l : *set)
      c += "log " + std::to_string(file_fnv1a(l.path)) + " " +
           std::to_string(l.format_path.empty() ? fnv1a("") : file_fnv1a(l.format_path)) + " " +
           hex_float(l.weight) + "\n";
  }
  char out[20];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(fnv1a(c)));
  return out;
}

}  // namespace armtwin::experiments::tuning
