#include "experiments/suite/suite.hpp"

#include "sim/io/text_io.hpp"

#include "experiments/scenario/toml_reader.hpp"
#include "experiments/suite/report.hpp"
#include "experiments/suite/tables.hpp"
#include "experiments/tuning/fusion_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>

namespace armtwin::experiments::suite {
namespace fs = std::filesystem;
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

int line_of(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

[[noreturn]] void fail_at(const std::string& file, const toml::node& n, const std::string& key,
                          const std::string& why) {
  throw SuiteError(file + ":" + std::to_string(line_of(n)) + ": key '" + key + "': " + why);
}

// A table of dotted-path overrides ({"motion.rate" = "3 deg/s"}), checked to be one.
toml::table read_overrides(const toml::table& t, std::string_view key, const std::string& file,
                           const std::string& prefix) {
  const toml::node* n = t.get(key);
  if (!n) return {};
  if (!n->is_table()) fail_at(file, *n, prefix + std::string(key), "must be a table of overrides");
  return *n->as_table();
}

// Rejects keys outside `allowed` (typos would otherwise be ignored silently).
void check_keys(const toml::table& t, std::initializer_list<std::string_view> allowed,
                const std::string& file, const std::string& prefix) {
  for (const auto& [k, v] : t) {
    bool ok = false;
    for (auto a : allowed) ok = ok || a == k.str();
    if (!ok)
      fail_at(file, v, (prefix.empty() ? "" : prefix + ".") + std::string(k.str()), "unknown key");
  }
}

std::string resolve(const std::string& rel, const fs::path& base_dir) {
  if (rel.empty()) return rel;
  const fs::path p(rel);
  return p.is_absolute() ? rel : (base_dir / p).lexically_normal().string();
}

// Sets a dotted path in a table, creating the tables on the way.
void set_dotted(toml::table& root, const std::string& path, const toml::node& value,
                const std::string& where) {
  toml::table* t = &root;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) throw SuiteError(where + ": bad override path '" + path + "'");
    if (dot == std::string::npos) {
      value.visit([&](const auto& v) { t->insert_or_assign(part, v); });
      return;
    }
    toml::node* child = t->get(part);
    if (!child) {
      t->insert_or_assign(part, toml::table{});
      child = t->get(part);
    }
    if (!child->is_table())
      throw SuiteError(where + ": override '" + path + "': '" + part + "' is not a table");
    t = child->as_table();
    start = dot + 1;
  }
}

void apply_overrides(toml::table& scenario, const toml::table& set, const std::string& where) {
  for (const auto& [k, v] : set) set_dotted(scenario, std::string(k.str()), v, where);
}

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c));
    if (ok)
      o += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!o.empty() && o.back() != '_')
      o += '_';
  }
  while (!o.empty() && o.back() == '_') o.pop_back();
  return o.empty() ? "point" : o;
}

Kind parse_kind(const std::string& s) {
  if (s == "static") return Kind::kStatic;
  if (s == "rig") return Kind::kRig;
  if (s == "elbow") return Kind::kElbow;
  if (s == "goniometer") return Kind::kGoniometer;
  return Kind::kTracking;
}

// Circular means of the true Euler angles over the scoring window, from the run's series.csv.
std::array<std::array<double, 3>, 2> truth_means(const std::string& csv, const Window& w) {
  std::ifstream in(csv);
  if (!in) throw SuiteError("cannot read " + csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cols.push_back(c);
  }
  std::array<std::array<int, 3>, 2> idx{};
  const char* nodes[2] = {"ua", "fa"};
  for (int n = 0; n < 2; ++n)
    for (int a = 0; a < 3; ++a) {
      const std::string want = std::string(nodes[n]) + "_true_" + kAngleKeys[a] + "_deg";
      idx[n][a] = -1;
      for (size_t i = 0; i < cols.size(); ++i)
        if (cols[i] == want) idx[n][a] = static_cast<int>(i);
      if (idx[n][a] < 0) throw SuiteError(csv + ": no column " + want);
    }
  std::array<std::array<double, 3>, 2> s{}, c{};
  std::vector<double> row;
  while (std::getline(in, line)) {
    row.clear();
    const char* p = line.c_str();
    while (*p) {
      char* end = nullptr;
      row.push_back(std::strtod(p, &end));
      p = end;
      if (*p == ',')
        ++p;
      else
        break;
    }
    if (row.empty() || !w.contains(row[0])) continue;
    for (int n = 0; n < 2; ++n)
      for (int a = 0; a < 3; ++a) {
        const double v = row[static_cast<size_t>(idx[n][a])] * kDeg;
        s[n][a] += std::sin(v);
        c[n][a] += std::cos(v);
      }
  }
  std::array<std::array<double, 3>, 2> m{};
  for (int n = 0; n < 2; ++n)
    for (int a = 0; a < 3; ++a) m[n][a] = std::atan2(s[n][a], c[n][a]);
  return m;
}

// "" if every name is a comparable algorithm or a fusion set and none repeats, else why not.
std::string check_algorithms(const std::vector<std::string>& names,
                             const std::map<std::string, std::string>& fusion_sets) {
  const auto& ok = comparable_algorithms();
  for (size_t i = 0; i < names.size(); ++i) {
    if (std::find(ok.begin(), ok.end(), names[i]) == ok.end() && !fusion_sets.count(names[i])) {
      std::string list;
      for (const auto& n : ok) list += (list.empty() ? "" : ", ") + n;
      for (const auto& [n, file] : fusion_sets) list += ", " + n;
      return "unknown algorithm '" + names[i] + "' (expected some of: " + list + ")";
    }
    for (size_t j = 0; j < i; ++j)
      if (names[j] == names[i]) return "algorithm '" + names[i] + "' is listed twice";
  }
  return "";
}

void progress_line(size_t done, size_t total, double elapsed_s, const std::string& what) {
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::fprintf(stderr, "\rsuite [%.*s%*s] %zu/%zu runs %5.1f s  %-28.28s", filled,
               "##############################", width - filled, "", done, total, elapsed_s,
               what.c_str());
  std::fflush(stderr);
}

}  // namespace

double student_t_975(int dof) {
  if (dof < 1) throw std::invalid_argument("student_t_975: dof must be at least 1");
  // P(|T| < t) for integer dof in closed form (Abramowitz & Stegun 26.7.3, 26.7.4), inverted by
  // bisection: it rises monotonically from 0 at t = 0.
  auto two_sided_mass = [dof](double t) {
    const double theta = std::atan(t / std::sqrt(static_cast<double>(dof)));
    const double c = std::cos(theta), s = std::sin(theta);
    if (dof == 1) return 2.0 * theta / std::numbers::pi;
    double sum = 1.0, term = 1.0;
    for (int k = dof % 2 == 1 ? 2 : 1; k <= dof - 3; k += 2) {
      term *= c * c * k / (k + 1);
      sum += term;
    }
    return dof % 2 == 1 ? 2.0 / std::numbers::pi * (theta + s * c * sum) : s * sum;
  };
  double lo = 0.0, hi = 1000.0;  // t(0.975, 1) = 12.7
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (two_sided_mass(mid) < 0.95 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double ci95_half_width(double std, int n) {
  return n < 2 ? 0.0 : student_t_975(n - 1) * std / std::sqrt(static_cast<double>(n));
}

std::string default_suite_path() {
  if (fs::exists("experiments/suite/suite.toml")) return "experiments/suite/suite.toml";
  return std::string(ARMTWIN_SOURCE_DIR) + "/experiments/suite/suite.toml";
}

SuiteDefinition load_suite_definition(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  const fs::path base = fs::path(path).parent_path();
  SuiteDefinition def;
  def.path = path;
  check_keys(root, {"suite", "experiment"}, path, "");
  if (root.get("suite")) {
    TableReader s(*root["suite"].as_table(), path, "suite");
    def.seeds = static_cast<int>(s.integer("seeds", 5));
    def.short_seeds = static_cast<int>(s.integer("short_seeds", 2));
    if (def.seeds < 1) s.fail("seeds", "must be at least 1");
    if (def.short_seeds < 1) s.fail("short_seeds", "must be at least 1");
    if (s.has("still_time")) {
      const std::string st = s.string("still_time");
      if (st != "end") {
        std::string why;
        const auto v = parse_quantity(st, Dimension::kTime, &why);
        if (!v) s.fail("still_time", "\"end\" or a time: " + why);
        def.still_time_s = *v;
      }
    }
    if (auto fs_table = s.sub("fusion_sets")) {
      for (const std::string& name : fs_table->keys()) {
        const auto& known = comparable_algorithms();
        if (std::find(known.begin(), known.end(), name) != known.end())
          fs_table->fail(name, "a fusion set cannot take the name of an algorithm");
        const std::string file = resolve(fs_table->string(name), base);
        // Checked now: its errors name the file, line and key.
        fusion::MahonyEkfParams<float> p;
        tuning::read_fusion_file(file, p);
        def.fusion_sets[name] = file;
      }
      fs_table->finish();
    }
    if (auto w = s.sub("ekf_sweep")) {
      EkfSweepDefinition sweep;
      sweep.experiment = w->string("experiment");
      const toml::table& wt = *root["suite"]["ekf_sweep"].as_table();
      for (const char* key : {"r0", "q"}) {
        const toml::node* n = wt.get(key);
        if (!n) continue;
        const toml::array* a = n->as_array();
        std::vector<double> v;
        if (a)
          for (const auto& x : *a) {
            const auto d = x.value<double>();
            if (!d || !std::isfinite(*d) || *d <= 0.0) {
              a = nullptr;
              break;
            }
            v.push_back(*d);
          }
        if (!a || v.empty())
          fail_at(path, *n, std::string("suite.ekf_sweep.") + key,
                  std::string(key) == "r0"
                      ? "must be a list of positive numbers: R = ekf_r0 [rad^2]"
                      : "must be a list of positive numbers: Q = ekf_q [rad^2/s]");
        (std::string(key) == "r0" ? sweep.params.r0_rad2 : sweep.params.q_rad2_s) = v;
      }
      check_keys(wt, {"experiment", "r0", "q"}, path, "suite.ekf_sweep");
      def.ekf_sweep = sweep;
    }
    if (s.has("algorithms")) {
      def.algorithms = s.strings("algorithms");
      if (const std::string why = check_algorithms(def.algorithms, def.fusion_sets);
          !why.empty())
        s.fail("algorithms", why);
    }
    s.finish();
  }
  const toml::array* exps = root["experiment"].as_array();
  if (!exps || exps->empty()) throw SuiteError(path + ": no [[experiment]]");
  for (size_t i = 0; i < exps->size(); ++i) {
    const toml::table* et = (*exps)[i].as_table();
    const std::string pre = "experiment[" + std::to_string(i) + "]";
    if (!et) fail_at(path, (*exps)[i], pre, "must be a table");
    TableReader r(*et, path, pre);
    Experiment e;
    e.id = r.string("id");
    for (const auto& other : def.experiments)
      if (other.id == e.id) r.fail("id", "duplicate experiment id '" + e.id + "'");
    e.title = r.string("title", e.id);
    e.kind = parse_kind(r.choice("kind", {"static", "rig", "elbow", "goniometer", "tracking"}));
    e.scenario = resolve(r.string("scenario", ""), base);
    e.set = read_overrides(*et, "set", path, pre + ".");
    e.short_set = read_overrides(*et, "short", path, pre + ".");
    check_keys(
        *et,
        {"id", "title", "kind", "scenario", "set", "short", "angle", "sign", "paper", "point",
         "compare", "series"},
        path, pre);
    e.compare = r.boolean("compare", true);
    e.series_every_point = r.choice("series", {"every_point", "first_point"}, "every_point") ==
                           "every_point";
    if (e.kind == Kind::kGoniometer) {
      const std::string a = r.choice("angle", {"roll", "pitch", "yaw"});
      e.angle = a == "roll" ? 0 : a == "pitch" ? 1 : 2;
      e.sign = r.number("sign", 1.0);
      if (e.sign != 1.0 && e.sign != -1.0) r.fail("sign", "must be 1 or -1");
    }
    if (et->get("paper")) {
      if (e.kind != Kind::kElbow) r.fail("paper", "only elbow experiments have a [paper] table");
      check_keys(*et->get("paper")->as_table(),
                 {"forearm.pitch", "forearm.yaw", "forearm.roll", "upper_arm.pitch",
                  "upper_arm.yaw", "upper_arm.roll"},
                 path, pre + ".paper");
      for (int n = 0; n < 2; ++n)
        for (int a = 0; a < 3; ++a) {
          const std::string key = std::string(kNodeKeys[n]) + "." + kAngleKeys[a];
          const toml::node* arr = et->get("paper")->as_table()->get(key);
          if (!arr) continue;
          if (!arr->is_array()) fail_at(path, *arr, pre + ".paper." + key, "must be numbers");
          for (const auto& x : *arr->as_array()) {
            if (!x.is_number()) fail_at(path, x, pre + ".paper." + key, "must be numbers");
            e.paper[n][a].push_back(x.value<double>().value());
          }
        }
    }
    if (const toml::node* pts = et->get("point")) {
      if (!pts->is_array_of_tables()) fail_at(path, *pts, pre + ".point", "must be [[...point]]");
      const auto& arr = *pts->as_array();
      for (size_t j = 0; j < arr.size(); ++j) {
        const toml::table& pt = *arr[j].as_table();
        const std::string ppre = pre + ".point[" + std::to_string(j) + "]";
        TableReader pr(pt, path, ppre);
        Point p;
        p.label = pr.string("label");
        p.scenario = resolve(pr.string("scenario", ""), base);
        p.set = read_overrides(pt, "set", path, ppre + ".");
        check_keys(pt, {"label", "scenario", "set", "forearm", "upper_arm"}, path, ppre);
        for (int n = 0; n < 2; ++n) {
          const toml::node* rn = pt.get(kNodeKeys[n]);
          if (!rn) continue;
          if (!rn->is_table()) pr.fail(kNodeKeys[n], "must be { set = ..., paper = [...] }");
          check_keys(*rn->as_table(), {"set", "paper"}, path, ppre + "." + kNodeKeys[n]);
          std::optional<TableReader> rd;
          rd.emplace(*rn->as_table(), path, ppre + "." + kNodeKeys[n]);
          if (e.kind != Kind::kGoniometer)
            pr.fail(kNodeKeys[n], "only goniometer points read a node's set angle");
          GonioRead& g = p.read[static_cast<size_t>(n)];
          g.used = true;
          g.set_deg = rd->number("set");
          const toml::node* paper = pt.at_path(std::string(kNodeKeys[n]) + ".paper").node();
          if (!paper || !paper->is_array() || paper->as_array()->size() != 2)
            rd->fail("paper", "must be [before, after] in degrees");
          g.paper_before_deg = (*paper->as_array())[0].value<double>().value_or(NAN);
          g.paper_after_deg = (*paper->as_array())[1].value<double>().value_or(NAN);
        }
        if (p.scenario.empty() && e.scenario.empty())
          pr.fail("scenario", "needs a scenario (here or in the experiment)");
        e.points.push_back(std::move(p));
      }
    }
    if (e.points.empty()) {
      if (e.scenario.empty()) r.fail("scenario", "required");
      Point p;
      p.label = e.id;
      e.points.push_back(p);
    }
    if (e.kind == Kind::kElbow)
      for (int n = 0; n < 2; ++n)
        for (int a = 0; a < 3; ++a)
          if (!e.paper[n][a].empty() && e.paper[n][a].size() != e.points.size())
            r.fail("paper", std::string(kNodeKeys[n]) + "." + kAngleKeys[a] +
                                " must have one value per point");
    def.experiments.push_back(std::move(e));
  }
  if (def.ekf_sweep) {
    const Experiment* target = nullptr;
    for (const auto& e : def.experiments)
      if (e.id == def.ekf_sweep->experiment) target = &e;
    const toml::node& at = *root["suite"]["ekf_sweep"]["experiment"].node();
    if (!target)
      fail_at(path, at, "suite.ekf_sweep.experiment",
              "no experiment '" + def.ekf_sweep->experiment + "'");
    if (target->kind != Kind::kRig)
      fail_at(path, at, "suite.ekf_sweep.experiment",
              "'" + target->id + "' is not a rig experiment (the sweep scores rig moves)");
  }
  return def;
}

std::string generate_scenario_text(const SuiteDefinition& def, size_t ei, size_t pi, int seed_index,
                                   bool short_run, const std::string& algorithm) {
  const Experiment& e = def.experiments.at(ei);
  const Point& p = e.points.at(pi);
  const std::string base = p.scenario.empty() ? e.scenario : p.scenario;
  toml::table t = parse_toml_file(base);
  const std::string where = def.path + " (experiment '" + e.id + "', point '" + p.label + "')";
  apply_overrides(t, e.set, where);
  apply_overrides(t, p.set, where);
  if (short_run) apply_overrides(t, e.short_set, where);
  const int64_t base_seed = t.at_path("scenario.seed").value<int64_t>().value_or(1);
  apply_overrides(
      t,
      toml::table{{"scenario.seed", base_seed + seed_index},
                  {"scenario.name", e.points.size() > 1 ? e.id + "_" + slug(p.label) : e.id}},
      where);
  if (!algorithm.empty()) {
    if (const std::string why = check_algorithms({algorithm}, def.fusion_sets); !why.empty())
      throw SuiteError(where + ": " + why);
    // "paper": the preset first, then the scenario's own [fusion] keys adjust it. A fusion set
    // runs the Mahony-EKF; its file is applied to the run's parameters (run_suite).
    if (def.fusion_sets.count(algorithm))
      apply_overrides(t, toml::table{{"fusion.algorithm", "mahony_ekf"}}, where);
    else if (algorithm == "paper")
      apply_overrides(
          t, toml::table{{"fusion.algorithm", "mahony_ekf"}, {"fusion.preset", "paper"}}, where);
    else
      apply_overrides(t, toml::table{{"fusion.algorithm", algorithm}}, where);
  }
  std::ostringstream os;
  os << "# Generated by `armtwin suite` from " << fs::path(base).filename().string()
     << ": experiment '" << e.id << "', point '" << p.label << "', seed index " << seed_index
     << (short_run ? " (short)" : "")
     << (algorithm.empty() ? std::string() : ", algorithm " + algorithm) << ".\n";
  os << t << "\n";
  return os.str();
}

SuiteResult run_suite(const SuiteOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::string def_path = opt.definition.empty() ? default_suite_path() : opt.definition;
  SuiteDefinition def = load_suite_definition(def_path);
  // The experiments chosen, in the definition's order.
  std::vector<size_t> chosen;
  for (const auto& want : opt.experiments) {
    bool found = false;
    for (size_t i = 0; i < def.experiments.size(); ++i)
      if (def.experiments[i].id == want) found = true;
    if (!found) {
      std::string ids;
      for (const auto& e : def.experiments) ids += (ids.empty() ? "" : ", ") + e.id;
      throw SuiteError("no experiment '" + want + "' in " + def_path + " (it has: " + ids + ")");
    }
  }
  for (size_t i = 0; i < def.experiments.size(); ++i) {
    bool take = opt.experiments.empty();
    for (const auto& want : opt.experiments) take = take || want == def.experiments[i].id;
    if (take) chosen.push_back(i);
  }
  const int seeds = opt.seeds > 0 ? opt.seeds : (opt.short_run ? def.short_seeds : def.seeds);
  // The side-by-side algorithms: the options' (none for {"none"}), else the definition's.
  std::vector<std::string> algorithms = opt.algorithms.empty() ? def.algorithms : opt.algorithms;
  if (algorithms.size() == 1 && algorithms[0] == "none") algorithms.clear();
  if (const std::string why = check_algorithms(algorithms, def.fusion_sets); !why.empty())
    throw SuiteError("--algorithms: " + why);
  const std::string python = opt.plots ? check_python(opt.python) : opt.python;

  if (!opt.fusion_file.empty()) {  // checked before any run (errors name file, line and key)
    fusion::MahonyEkfParams<float> p;
    tuning::read_fusion_file(opt.fusion_file, p);
  }

  SuiteResult res;
  res.out_dir = opt.out_dir;
  sim::io::prepare_output_dir(opt.out_dir);
  if (!opt.fusion_file.empty()) {
    sim::io::copy_file_atomically(opt.fusion_file, opt.out_dir + "/fusion.toml");
    res.notes.push_back("every run's [fusion] is adjusted by " + opt.fusion_file +
                        " (copied to fusion.toml), over its scenario's own keys");
  }
  const std::string revision = opt.revision.empty() ? project_revision() : opt.revision;

  // Every run's scenario file first (so a bad override fails before any physics runs).
  struct Job {
    RunRecord rec;
    std::string scenario_path;
    bool runs_mahony_ekf = false;  // its scenario's nodes run the Mahony-EKF
    std::string truth_key;         // runs with the same key replay one truth
    size_t group = 0;              // index of its truth_key's group
    std::optional<EkfSweepStream> sweep;  // a run of [suite.ekf_sweep]'s experiment as defined
  };
  const bool sweep_on = def.ekf_sweep && [&] {
    for (size_t ei : chosen)
      if (def.experiments[ei].id == def.ekf_sweep->experiment) return true;
    return false;
  }();
  EkfSweepParams sweep_params;
  if (def.ekf_sweep) {
    sweep_params = def.ekf_sweep->params;
    sweep_params.jobs = 1;  // each run sweeps its own stream on its worker
  }
  std::vector<Job> jobs;
  // The runs as defined (algorithm ""), then one set per side-by-side algorithm under
  // algorithms/<name>/.
  // A "mahony_ekf" run whose run as defined already runs the Mahony-EKF would repeat it: that
  // run's record is reused.
  std::vector<std::string> sets = {""};
  sets.insert(sets.end(), algorithms.begin(), algorithms.end());
  std::vector<size_t> reused;  // indices into jobs of defined runs that serve as "mahony_ekf"
  for (const std::string& algorithm : sets) {
    // Every set visits the runs in the order of the defined set, whose jobs come first: the
    // defined run of this one is jobs[defined].
    size_t defined = 0;
    for (size_t ei : chosen) {
      const Experiment& e = def.experiments[ei];
      if (!algorithm.empty() && !e.compare) {
        defined += e.points.size() * static_cast<size_t>(seeds);
        continue;
      }
      for (size_t pi = 0; pi < e.points.size(); ++pi)
        for (int s = 0; s < seeds; ++s, ++defined) {
          // The chosen scenario is the defined one with fusion.algorithm = "mahony_ekf", so
          // where the defined run already runs the Mahony-EKF the two are the same run.
          if (algorithm == "mahony_ekf" && jobs[defined].runs_mahony_ekf) {
            reused.push_back(defined);
            continue;
          }
          Job j;
          j.rec.experiment = ei;
          j.rec.point = pi;
          j.rec.algorithm = algorithm;
          j.rec.seed_index = s;
          j.rec.dir = (algorithm.empty() ? "runs/" : "algorithms/" + algorithm + "/") + e.id;
          if (e.points.size() > 1) j.rec.dir.append("/").append(slug(e.points[pi].label));
          j.rec.dir.append("/seed_").append(std::to_string(s));
          const std::string dir = opt.out_dir + "/" + j.rec.dir;
          sim::io::prepare_output_dir(dir);
          j.scenario_path = dir + "/scenario.toml";
          sim::io::write_file_atomically(
              j.scenario_path, generate_scenario_text(def, ei, pi, s, opt.short_run, algorithm));
          // Validate now: errors name the generated file and the key.
          const Scenario sc = load_scenario(j.scenario_path);
          j.runs_mahony_ekf = load_run_config(sc).system.node[0].firmware.algorithm ==
                              fusion::Algorithm::kMahonyEkf;
          j.rec.seed = sc.seed;
          j.truth_key = opt.share_truth ? truth_key(sc) : j.rec.dir;
          jobs.push_back(std::move(j));
        }
    }
  }

  const int n_threads_for_plots = std::max(
      1,
      opt.jobs > 0 ? opt.jobs : std::min(2, static_cast<int>(std::thread::hardware_concurrency())));
  const bool progress = opt.progress < 0 ? isatty(STDERR_FILENO) != 0 : opt.progress > 0;
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int n_threads = std::max(
      1, std::min<int>(opt.jobs > 0 ? opt.jobs : std::min(2, hw), static_cast<int>(jobs.size())));
  // Runs with the same truth_key form a group: its truth is recorded once, replayed by each of
  // its runs and released after the last. A worker takes a run whose truth is recorded before it
  // records another, so at most about one truth per worker is held at a time. A group of one
  // generates its truth as it runs.
  struct Group {
    std::vector<size_t> jobs;
    std::shared_ptr<const RecordedTruth> truth;
    size_t left = 0;  // runs not finished
  };
  std::vector<Group> groups;
  {
    std::map<std::string, size_t> group_of;
    for (size_t i = 0; i < jobs.size(); ++i) {
      const auto [it, fresh] = group_of.emplace(jobs[i].truth_key, groups.size());
      if (fresh) groups.emplace_back();
      groups[it->second].jobs.push_back(i);
      jobs[i].group = it->second;
      ++groups[it->second].left;
    }
  }
  std::deque<size_t> ready;  // jobs whose truth is recorded
  size_t next_group = 0, recording = 0, truths = 0;
  std::atomic<size_t> done{0};
  std::mutex mu;
  std::condition_variable cv, progress_cv;
  std::string first_error, last_name;
  auto fail = [&](const std::string& what) {  // with mu held
    if (first_error.empty()) first_error = what;
    cv.notify_all();
  };
  auto run_job = [&](size_t i, const RecordedTruth* truth) {  // without mu held
    Job& j = jobs[i];
    std::string error;
    try {
      const Scenario sc = load_scenario(j.scenario_path);
      RunConfig rc = load_run_config(sc);
      if (auto set = def.fusion_sets.find(j.rec.algorithm); set != def.fusion_sets.end())
        for (auto& node : rc.system.node)
          tuning::read_fusion_file(set->second, node.firmware.fusion);
      if (!opt.fusion_file.empty())
        for (auto& node : rc.system.node)
          tuning::read_fusion_file(opt.fusion_file, node.firmware.fusion);
      RunOutputs out;
      out.dir = opt.out_dir + "/" + j.rec.dir;
      out.series_every = 10;
      out.progress = false;
      out.revision = revision;
      const bool sweep =
          sweep_on && j.rec.algorithm.empty() &&
          def.experiments[j.rec.experiment].id == def.ekf_sweep->experiment;
      std::optional<StreamRecorder> recorder;
      if (sweep) {
        recorder.emplace(sc, rc);
        out.on_tick = recorder->on_tick();
      }
      j.rec.result = run_scenario(sc, rc, out, truth);
      // A failed run's statistics are over no estimate: no table may show them as a result.
      if (j.rec.result.faults.failed())
        throw std::runtime_error("the run failed: " + j.rec.result.faults.failures.front() +
                                 " (" + out.dir + "/metrics.json)");
      if (sweep) {
        EkfSweepParams p = sweep_params;
        p.settle_band_rad = rc.settle_band_rad;
        const SensorStream stream = recorder->take();
        j.sweep =
            sweep_stream(stream, def.experiments[j.rec.experiment].points[j.rec.point].label, p);
      }
      j.rec.truth_mean_rad = truth_means(out.dir + "/series.csv", rc.window);
    } catch (const std::exception& ex) {
      error = j.rec.dir + ": " + ex.what();
    }
    std::lock_guard<std::mutex> l(mu);
    if (!error.empty()) fail(error);
    last_name = j.rec.dir;
    done.fetch_add(1);
    progress_cv.notify_all();
  };
  auto worker = [&] {
    std::unique_lock<std::mutex> l(mu);
    while (first_error.empty()) {
      if (!ready.empty()) {
        const size_t i = ready.front();
        ready.pop_front();
        Group& g = groups[jobs[i].group];
        std::shared_ptr<const RecordedTruth> truth = g.truth;
        l.unlock();
        run_job(i, truth.get());
        truth.reset();
        l.lock();
        if (--g.left == 0) g.truth.reset();
        continue;
      }
      if (next_group < groups.size()) {
        Group& g = groups[next_group++];
        ++truths;
        if (g.jobs.size() == 1) {
          l.unlock();
          run_job(g.jobs[0], nullptr);
          l.lock();
          continue;
        }
        ++recording;
        l.unlock();
        std::shared_ptr<const RecordedTruth> truth;
        std::string error;
        try {
          truth = std::make_shared<const RecordedTruth>(
              record_truth(load_scenario(jobs[g.jobs[0]].scenario_path).truth));
        } catch (const std::exception& ex) {
          error = jobs[g.jobs[0]].rec.dir + " (its truth): " + ex.what();
        }
        l.lock();
        --recording;
        if (!error.empty()) {
          fail(error);
          break;
        }
        g.truth = std::move(truth);
        ready.insert(ready.end(), g.jobs.begin(), g.jobs.end());
        cv.notify_all();
        continue;
      }
      if (recording == 0) break;  // nothing left to run or to wait for
      cv.wait(l);
    }
    cv.notify_all();
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < n_threads; ++t) pool.emplace_back(worker);
  if (progress) {
    std::unique_lock<std::mutex> l(mu);
    while (done.load() < jobs.size() && first_error.empty()) {
      progress_cv.wait_for(l, std::chrono::milliseconds(250));
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      progress_line(done.load(), jobs.size(), el, last_name);
    }
  }
  for (auto& t : pool) t.join();
  if (progress) std::fputc('\n', stderr);
  if (!first_error.empty()) throw SuiteError("run failed: " + first_error);
  res.runs_executed = jobs.size();
  res.truths_generated = truths;
  for (size_t k : reused) {
    RunRecord r = jobs[k].rec;
    r.algorithm = "mahony_ekf";
    res.algorithm_runs.push_back(std::move(r));
  }
  if (sweep_on) {
    std::vector<EkfSweepStream> swept;
    for (auto& j : jobs)
      if (j.sweep) swept.push_back(std::move(*j.sweep));
    const double r0 = swept.empty() ? 0.0 : swept[0].default_r0_rad2;
    const double q = swept.empty() ? 0.0 : swept[0].default_q_rad2_s;
    res.ekf_sweep = collect_ekf_sweep(std::move(swept), sweep_params, r0, q);
  }
  for (auto& j : jobs)
    (j.rec.algorithm.empty() ? res.runs : res.algorithm_runs).push_back(std::move(j.rec));
  res.runs_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  // Tables, plots, stills, report.
  std::vector<ExperimentTables> tabs;
  for (size_t ei : chosen) tabs.push_back(make_tables(def, ei, res.runs, res.notes));
  std::optional<Table> side_by_side;
  std::optional<Table> on_recordings;
  if (!algorithms.empty()) {
    side_by_side = algorithm_table(def, chosen, algorithms, res.algorithm_runs);
    const std::string dir = opt.recordings_dir.empty()
                                ? std::string(ARMTWIN_BINARY_DIR) + "/data/broad"
                                : opt.recordings_dir;
    if (fs::is_directory(dir)) {
      on_recordings = recordings_table(algorithms, dir, def.fusion_sets);
    } else {
      res.notes.push_back("no recordings table: " + dir + " is not a directory of trials");
    }
  }
  ReportInputs ri;
  ri.def = &def;
  ri.algorithms = side_by_side ? &*side_by_side : nullptr;
  ri.recordings = on_recordings ? &*on_recordings : nullptr;
  ri.algorithm_runs = &res.algorithm_runs;
  ri.ekf_sweep = res.ekf_sweep ? &*res.ekf_sweep : nullptr;
  ri.chosen = chosen;
  ri.runs = &res.runs;
  ri.tables = &tabs;
  ri.out_dir = opt.out_dir;
  ri.revision = revision;
  ri.seeds = seeds;
  ri.short_run = opt.short_run;
  ri.python = python;
  if (opt.plots && python != opt.python)
    res.notes.push_back("plotted with " + python + " ('" + opt.python +
                        "' on PATH cannot import matplotlib)");
  ri.plots = opt.plots;
  ri.stills = opt.stills;
  ri.plot_processes = n_threads_for_plots;
  ri.plots_s = &res.plots_s;
  ri.stills_s = &res.stills_s;
  res.summary = write_report(ri, res.notes);
  res.report_html = opt.out_dir + "/index.html";
  res.summary_json = opt.out_dir + "/summary.json";
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace armtwin::experiments::suite
