// Reading a suite definition file (docs/suite.md, "The suite file"): every key checked, errors
// naming the file, the line and the key.
#include "experiments/suite/suite.hpp"

#include "sim/io/data_dir.hpp"
#include "sim/io/toml_reader.hpp"

#include "experiments/suite/suite_internal.hpp"
#include "firmware/tools/fusion_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

namespace armtwin::experiments::suite {
namespace fs = std::filesystem;
namespace {

// A table of dotted-path overrides ({"motion.rate" = "3 deg/s"}), checked to be one.
toml::table read_overrides(const TableReader& r, std::string_view key) {
  const toml::node* n = r.table().get(key);
  if (!n) return {};
  if (!n->is_table()) r.fail_at(*n, key, "must be a table of overrides");
  return *n->as_table();
}

// A path written in the suite file, relative to its folder (docs/suite.md).
std::string resolve(const std::string& rel, const fs::path& base_dir) {
  if (rel.empty()) return rel;
  const fs::path p(rel);
  return p.is_absolute() ? rel : (base_dir / p).lexically_normal().string();
}

Kind parse_kind(const std::string& s) {
  if (s == "static") return Kind::kStatic;
  if (s == "rig") return Kind::kRig;
  if (s == "elbow") return Kind::kElbow;
  if (s == "goniometer") return Kind::kGoniometer;
  return Kind::kTracking;
}

}  // namespace

namespace detail {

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

}  // namespace detail

std::string default_suite_path() {
  if (fs::exists("experiments/suite/suite.toml")) return "experiments/suite/suite.toml";
  return sim::io::data_path("experiments/suite/suite.toml");
}

SuiteDefinition load_suite_definition(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  const fs::path base = fs::path(path).parent_path();
  SuiteDefinition def;
  def.path = path;
  TableReader top(root, path, "");
  top.only({"suite", "experiment"});
  if (auto s = top.sub("suite")) {
    def.seeds = static_cast<int>(s->integer("seeds", 5));
    def.short_seeds = static_cast<int>(s->integer("short_seeds", 2));
    if (def.seeds < 1) s->fail("seeds", "must be at least 1");
    if (def.short_seeds < 1) s->fail("short_seeds", "must be at least 1");
    if (s->has("still_time")) {
      const std::string st = s->string("still_time");
      if (st != "end") {
        std::string why;
        const auto v = parse_quantity(st, Dimension::kTime, &why);
        if (!v) s->fail("still_time", "\"end\" or a time: " + why);
        def.still_time_s = *v;
      }
    }
    if (auto fs_table = s->sub("fusion_sets")) {
      for (const std::string& name : fs_table->keys()) {
        const auto& known = comparable_algorithms();
        if (std::find(known.begin(), known.end(), name) != known.end())
          fs_table->fail(name, "a fusion set cannot take the name of an algorithm");
        const std::string file = resolve(fs_table->string(name), base);
        // Checked now: its errors name the file, line and key.
        fusion::MahonyEkfParams<float> p;
        firmware::tools::read_fusion_file(file, p);
        def.fusion_sets[name] = file;
      }
      fs_table->finish();
    }
    if (auto w = s->sub("ekf_sweep")) {
      EkfSweepDefinition sweep;
      sweep.experiment = w->string("experiment");
      const toml::table& wt = w->table();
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
          w->fail_at(*n, key,
                     std::string(key) == "r0"
                         ? "must be a list of positive numbers: R = ekf_r0 [rad^2]"
                         : "must be a list of positive numbers: Q = ekf_q [rad^2/s]");
        (std::string(key) == "r0" ? sweep.params.r0_rad2 : sweep.params.q_rad2_s) = v;
      }
      w->only({"experiment", "r0", "q"});
      def.ekf_sweep = sweep;
    }
    if (s->has("algorithms")) {
      def.algorithms = s->strings("algorithms");
      if (const std::string why = detail::check_algorithms(def.algorithms, def.fusion_sets);
          !why.empty())
        s->fail("algorithms", why);
    }
    s->finish();
  }
  const toml::array* exps = root["experiment"].as_array();
  if (!exps || exps->empty()) throw SuiteError(path + ": no [[experiment]]");
  for (size_t i = 0; i < exps->size(); ++i) {
    const toml::table* et = (*exps)[i].as_table();
    const std::string pre = "experiment[" + std::to_string(i) + "]";
    if (!et) top.fail_at((*exps)[i], pre, "must be a table");
    TableReader r(*et, path, pre);
    Experiment e;
    e.id = r.string("id");
    for (const auto& other : def.experiments)
      if (other.id == e.id) r.fail("id", "duplicate experiment id '" + e.id + "'");
    e.title = r.string("title", e.id);
    e.kind = parse_kind(r.choice("kind", {"static", "rig", "elbow", "goniometer", "tracking"}));
    e.scenario = resolve(r.string("scenario", ""), base);
    e.set = read_overrides(r, "set");
    e.short_set = read_overrides(r, "short");
    r.only({"id", "title", "kind", "scenario", "set", "short", "angle", "sign", "paper", "point",
            "compare", "series"});
    e.compare = r.boolean("compare", true);
    e.series_every_point =
        r.choice("series", {"every_point", "first_point"}, "every_point") == "every_point";
    if (e.kind == Kind::kGoniometer) {
      const std::string a = r.choice("angle", {"roll", "pitch", "yaw"});
      e.angle = a == "roll" ? 0 : a == "pitch" ? 1 : 2;
      e.sign = r.number("sign", 1.0);
      if (e.sign != 1.0 && e.sign != -1.0) r.fail("sign", "must be 1 or -1");
    }
    if (r.has("paper")) {
      if (e.kind != Kind::kElbow) r.fail("paper", "only elbow experiments have a [paper] table");
      const std::optional<TableReader> pp = r.sub("paper");
      pp->only({"forearm.pitch", "forearm.yaw", "forearm.roll", "upper_arm.pitch", "upper_arm.yaw",
                "upper_arm.roll"});
      for (int n = 0; n < 2; ++n)
        for (int a = 0; a < 3; ++a) {
          const std::string key = std::string(kNodeKeys[n]) + "." + kAngleKeys[a];
          const toml::node* arr = pp->table().get(key);
          if (!arr) continue;
          if (!arr->is_array()) pp->fail_at(*arr, key, "must be numbers");
          for (const auto& x : *arr->as_array()) {
            if (!x.is_number()) pp->fail_at(x, key, "must be numbers");
            e.paper[n][a].push_back(x.value<double>().value());
          }
        }
    }
    if (const toml::node* pts = et->get("point")) {
      if (!pts->is_array_of_tables()) r.fail_at(*pts, "point", "must be [[...point]]");
      const auto& arr = *pts->as_array();
      for (size_t j = 0; j < arr.size(); ++j) {
        const toml::table& pt = *arr[j].as_table();
        const std::string ppre = pre + ".point[" + std::to_string(j) + "]";
        TableReader pr(pt, path, ppre);
        Point p;
        p.label = pr.string("label");
        p.scenario = resolve(pr.string("scenario", ""), base);
        p.set = read_overrides(pr, "set");
        pr.only({"label", "scenario", "set", "forearm", "upper_arm"});
        for (int n = 0; n < 2; ++n) {
          const toml::node* rn = pt.get(kNodeKeys[n]);
          if (!rn) continue;
          if (!rn->is_table()) pr.fail(kNodeKeys[n], "must be { set = ..., paper = [...] }");
          std::optional<TableReader> rd;
          rd.emplace(*rn->as_table(), path, ppre + "." + kNodeKeys[n]);
          rd->only({"set", "paper"});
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
    const TableReader w(*root["suite"]["ekf_sweep"].as_table(), path, "suite.ekf_sweep");
    if (!target) w.fail("experiment", "no experiment '" + def.ekf_sweep->experiment + "'");
    if (target->kind != Kind::kRig)
      w.fail("experiment",
             "'" + target->id + "' is not a rig experiment (the sweep scores rig moves)");
  }
  return def;
}

}  // namespace armtwin::experiments::suite
