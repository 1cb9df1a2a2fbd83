#include "experiments/tuning/tuner.hpp"

#include "experiments/tuning/batch_eval.hpp"
#include "experiments/tuning/fusion_file.hpp"
#include "experiments/tuning/log_streams.hpp"

#include "sim/io/text_io.hpp"

#include "experiments/scenario/scenario.hpp"

#include <algorithm>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace armtwin::experiments::tuning {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kBad = 1e9;  // objective of a non-finite result

std::string hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

int axis_of(const std::string& suffix) {
  if (suffix == "roll") return 0;
  if (suffix == "pitch") return 1;
  if (suffix == "yaw") return 2;
  return -1;
}

// Splits "ekf_q.pitch" into its [fusion] key and axis (-1: all three). A tunable key is a number,
// a quantity (tuned in its SI unit) or, per angle or all three, a vector of fusion_keys().
const FusionKey* split_key(const std::string& key, std::string& base, int& axis) {
  const auto dot = key.find('.');
  base = key.substr(0, dot);
  axis = -1;
  const FusionKey* k = find_fusion_key(base);
  if (!k || k->kind == FusionKey::Kind::kFlag) return nullptr;
  if (dot != std::string::npos) {
    axis = axis_of(key.substr(dot + 1));
    if (axis < 0 || k->kind != FusionKey::Kind::kVector) return nullptr;
  }
  return k;
}

int line_of(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

// Rejects keys of `t` not in `allowed`, naming file, line and key.
void check_keys(const toml::table& t, const std::string& file, const std::string& prefix,
                const std::vector<std::string>& allowed) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw ScenarioError(file, line_of(v), 0, prefix.empty() ? key : prefix + "." + key,
                          "unknown key");
  }
}

std::string resolve_path(const std::string& p, const std::string& relative_to_file) {
  if (std::filesystem::exists(p) || std::filesystem::path(p).is_absolute()) return p;
  const auto alt = std::filesystem::path(relative_to_file).parent_path() / p;
  if (std::filesystem::exists(alt)) return alt.string();
  const auto src = std::filesystem::path(ARMTWIN_SOURCE_DIR) / p;
  if (std::filesystem::exists(src)) return src.string();
  return p;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

bool is_param_key(const std::string& key) {
  std::string base;
  int axis;
  return split_key(key, base, axis) != nullptr;
}

void apply_param(fusion::MahonyEkfParams<float>& p, const std::string& key, double value) {
  std::string base;
  int axis;
  const FusionKey* k = split_key(key, base, axis);
  if (!k) throw std::invalid_argument("unknown fusion parameter " + key);
  const float v = static_cast<float>(value);
  if (k->kind != FusionKey::Kind::kVector) {
    *k->number(p) = v;
  } else if (axis < 0) {
    *k->vector(p) = fusion::Vec3<float>::Constant(v);
  } else {
    (*k->vector(p))[axis] = v;
  }
}

double get_param(const fusion::MahonyEkfParams<float>& p, const std::string& key) {
  std::string base;
  int axis;
  const FusionKey* k = split_key(key, base, axis);
  if (!k) throw std::invalid_argument("unknown fusion parameter " + key);
  fusion::MahonyEkfParams<float> q = p;  // the table's accessors take a mutable set
  if (k->kind != FusionKey::Kind::kVector) return *k->number(q);
  return (*k->vector(q))[std::max(axis, 0)];
}

bool is_filter_param_key(const std::string& key) {
  const FilterKey* k = find_filter_key(key);
  return k && k->kind != FusionKey::Kind::kFlag;
}

void apply_filter_param(fusion::FilterSettings<float>& s, const std::string& key, double value) {
  if (const FilterKey* k = find_filter_key(key); k && k->number) {
    *k->number(s) = static_cast<float>(value);
    return;
  }
  apply_param(s.mahony_ekf, key, value);
}

double get_filter_param(const fusion::FilterSettings<float>& s, const std::string& key) {
  if (const FilterKey* k = find_filter_key(key); k && k->number) {
    fusion::FilterSettings<float> c = s;  // the table's accessors take a mutable set
    return *k->number(c);
  }
  return get_param(s.mahony_ekf, key);
}

bool tunes_only_ekf(const TuneDefinition& def) {
  for (const auto& p : def.params) {
    std::string base;
    int axis;
    const FusionKey* k = split_key(p.key, base, axis);
    if (!k || k->mahony) return false;
  }
  return true;
}

double to_value(const ParamSpec& s, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (s.log) return std::exp(std::log(s.min) + u * (std::log(s.max) - std::log(s.min)));
  return s.min + u * (s.max - s.min);
}

double to_unit(const ParamSpec& s, double value) {
  double u = s.log ? (std::log(value) - std::log(s.min)) / (std::log(s.max) - std::log(s.min))
                   : (value - s.min) / (s.max - s.min);
  return std::clamp(u, 0.0, 1.0);
}

StreamMetrics stream_metrics(const StreamScore& s, const ObjectiveSpec& o) {
  StreamMetrics m;
  int nodes = 0;
  for (int n = 0; n < 2; ++n) {
    if (!o.node[n]) continue;
    const NodeScore& ns = s[n][o.method];
    ++nodes;
    m.total_rms_deg += ns.total.rms() * kRadToDeg;
    m.heading_rms_deg += ns.heading.rms() * kRadToDeg;
    m.inclination_rms_deg += ns.inclination.rms() * kRadToDeg;
    m.worst_deg = std::max(m.worst_deg, ns.total.max_abs() * kRadToDeg);
  }
  if (nodes > 0) {
    m.total_rms_deg /= nodes;
    m.heading_rms_deg /= nodes;
    m.inclination_rms_deg /= nodes;
  }
  return m;
}

double combine(const StreamMetrics& m, const ObjectiveSpec& o) {
  const double v = o.w_total_rms * m.total_rms_deg + o.w_heading_rms * m.heading_rms_deg +
                   o.w_inclination_rms * m.inclination_rms_deg + o.w_worst * m.worst_deg;
  return std::isfinite(v) ? v : kBad;
}

size_t thread_count(int jobs) {
  return jobs > 0 ? static_cast<size_t>(jobs) : std::max(1u, std::thread::hardware_concurrency());
}

void parallel_for(size_t n, int jobs, const std::function<void(size_t)>& fn) {
  const size_t threads = std::max<size_t>(1, std::min(thread_count(jobs), n));
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::vector<std::thread> pool;
  for (size_t t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (size_t i; (i = next.fetch_add(1)) < n;) {
        try {
          fn(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
          next = n;
        }
      }
    });
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

// ---------------------------------------------------------------------------------------------
// Journal: one line per point, "u0,u1,...<TAB>objective<TAB>extra0,extra1,..." in hex floats.

std::string Journal::key(const std::vector<double>& u) {
  std::string k;
  for (size_t i = 0; i < u.size(); ++i) {
    if (i) k += ",";
    k += hex(u[i]);
  }
  return k;
}

static std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    size_t used = 0;
    out.push_back(std::stod(item, &used));
    if (used != item.size()) throw std::invalid_argument(item);
  }
  return out;
}

void Journal::load() {
  std::ifstream in(path_, std::ios::binary);
  if (!in) return;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t pos = 0;
  int line = 0;
  static const std::string kDefinition = "# definition ";
  std::string found;
  bool any = false;
  while (true) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // no newline: a torn last line, dropped
    const std::string l = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line;
    if (l.rfind(kDefinition, 0) == 0) found = l.substr(kDefinition.size());
    if (l.empty() || l[0] == '#') continue;
    any = true;
    const auto t1 = l.find('\t');
    const auto t2 = t1 == std::string::npos ? t1 : l.find('\t', t1 + 1);
    try {
      if (t2 == std::string::npos) throw std::invalid_argument("fields");
      Evaluation e;
      e.u = parse_list(l.substr(0, t1));
      e.objective = std::stod(l.substr(t1 + 1, t2 - t1 - 1));
      e.extra = parse_list(l.substr(t2 + 1));
      add(e);
    } catch (const std::exception&) {
      throw std::runtime_error(path_ + ":" + std::to_string(line) + ": bad journal line");
    }
  }
  if (any && !definition_.empty() && found != definition_)
    throw std::runtime_error(
        path_ + ": this journal was written for another definition (definition " +
        (found.empty() ? std::string("unknown") : found) + ", this one " + definition_ +
        "): its parameters, bounds, objective, filter or streams differ, so its values do not "
        "apply. Remove it, or tune into another directory (-o DIR)");
}

void Journal::save() const {
  if (path_.empty()) return;
  std::string text = "# armtwin tune journal: unit-cube point, objective, extras (hex floats)\n";
  if (!definition_.empty()) text += "# definition " + definition_ + "\n";
  for (const auto& [k, e] : map_) {
    text += k + "\t" + hex(e.objective) + "\t";
    for (size_t i = 0; i < e.extra.size(); ++i) {
      if (i) text += ",";
      text += hex(e.extra[i]);
    }
    text += "\n";
  }
  sim::io::write_file_atomically(path_, text);
}

void Journal::merge(const Journal& other) {
  for (const auto& [k, e] : other.map_) {
    auto it = map_.find(k);
    if (it != map_.end() && (it->second.objective != e.objective || it->second.extra != e.extra))
      throw std::runtime_error("journals disagree at point " + k + " (" + path_ + ", " +
                               other.path_ + "): were they made with the same streams?");
    map_[k] = e;
  }
}

const Evaluation* Journal::find(const std::vector<double>& u) const {
  auto it = map_.find(key(u));
  return it == map_.end() ? nullptr : &it->second;
}

void Journal::add(const Evaluation& e) {
  map_[key(e.u)] = e;
}

// ---------------------------------------------------------------------------------------------
// Search.

std::vector<std::vector<double>> grid_points(int dims, int per_dim) {
  std::vector<std::vector<double>> pts;
  if (per_dim < 2 || dims <= 0) return pts;
  size_t total = 1;
  for (int d = 0; d < dims; ++d) total *= static_cast<size_t>(per_dim);
  pts.reserve(total);
  for (size_t i = 0; i < total; ++i) {
    std::vector<double> u(static_cast<size_t>(dims));
    size_t r = i;
    for (int d = 0; d < dims; ++d) {
      // Cell centres: the grid never sits on a bound (kp = 0 and the like).
      u[static_cast<size_t>(d)] = (static_cast<double>(r % per_dim) + 0.5) / per_dim;
      r /= static_cast<size_t>(per_dim);
    }
    pts.push_back(std::move(u));
  }
  return pts;
}

namespace {

class Searcher {
 public:
  Searcher(const BatchObjective& f, Journal* j, const std::function<void(const SearchResult&)>& cb)
      : f_(f), journal_(j), cb_(cb) {}

  std::vector<Evaluation> batch(const std::vector<std::vector<double>>& pts, const char* phase) {
    std::vector<Evaluation> out(pts.size());
    std::vector<std::vector<double>> missing;
    std::map<std::string, size_t> missing_index;
    std::vector<int> from_missing(pts.size(), -1);
    for (size_t i = 0; i < pts.size(); ++i) {
      const std::string k = Journal::key(pts[i]);
      if (const Evaluation* e = journal_ ? journal_->find(pts[i]) : nullptr) {
        out[i] = *e;
      } else if (auto it = local_.find(k); it != local_.end()) {
        out[i] = it->second;
      } else {
        auto [it2, fresh] = missing_index.emplace(k, missing.size());
        if (fresh) missing.push_back(pts[i]);
        from_missing[i] = static_cast<int>(it2->second);
      }
    }
    if (!missing.empty()) {
      std::vector<Evaluation> got = f_(missing);
      if (got.size() != missing.size()) throw std::logic_error("objective returned wrong count");
      for (size_t m = 0; m < missing.size(); ++m) {
        got[m].u = missing[m];
        if (!std::isfinite(got[m].objective)) got[m].objective = kBad;
        if (journal_)
          journal_->add(got[m]);
        else
          local_[Journal::key(missing[m])] = got[m];
      }
      for (size_t i = 0; i < pts.size(); ++i)
        if (from_missing[i] >= 0) out[i] = got[static_cast<size_t>(from_missing[i])];
      res_.evaluated += static_cast<int>(missing.size());
      if (journal_) journal_->save();
    }
    for (size_t i = 0; i < pts.size(); ++i) {
      out[i].u = pts[i];
      if (!traced_.insert(Journal::key(pts[i])).second) continue;
      TraceRow row{static_cast<int>(res_.trace.size()), phase, out[i]};
      if (res_.trace.empty() || out[i].objective < res_.best.objective) res_.best = out[i];
      res_.trace.push_back(std::move(row));
    }
    if (cb_) cb_(res_);
    return out;
  }
  SearchResult& result() { return res_; }

 private:
  const BatchObjective& f_;
  Journal* journal_;
  const std::function<void(const SearchResult&)>& cb_;
  std::map<std::string, Evaluation> local_;
  std::set<std::string> traced_;
  SearchResult res_;
};

std::vector<double> clamp01(std::vector<double> x) {
  for (auto& v : x) v = std::clamp(v, 0.0, 1.0);
  return x;
}

}  // namespace

SearchResult search(int dims, const BatchObjective& f, const SearchConfig& cfg, Journal* journal,
                    const std::function<void(const SearchResult&)>& after_batch) {
  if (dims <= 0) throw std::invalid_argument("nothing to tune: no parameters");
  Searcher s(f, journal, after_batch);
  const size_t d = static_cast<size_t>(dims);

  // 1. Coarse grid (only this shard of it when sharded), in chunks so the journal grows steadily.
  const auto grid = grid_points(dims, cfg.grid);
  if (cfg.shard_count < 1 || cfg.shard_index < 0 || cfg.shard_index >= cfg.shard_count)
    throw std::invalid_argument("bad shard " + std::to_string(cfg.shard_index) + "/" +
                                std::to_string(cfg.shard_count));
  std::vector<std::vector<double>> mine;
  for (size_t i = 0; i < grid.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(cfg.shard_count)) == cfg.shard_index)
      mine.push_back(grid[i]);
  for (size_t b = 0; b < mine.size(); b += 64)
    s.batch({mine.begin() + static_cast<long>(b),
             mine.begin() + static_cast<long>(std::min(mine.size(), b + 64))},
            "grid");
  if (cfg.shard_count > 1) {
    s.result().complete = false;
    return s.result();
  }

  // 2. Nelder-Mead from the best grid point (or the given start), in the unit cube.
  std::vector<double> x0 = !s.result().trace.empty() ? s.result().best.u
                           : cfg.start_u.size() == d ? cfg.start_u
                                                     : std::vector<double>(d, 0.5);
  std::mt19937_64 rng(cfg.seed);
  std::vector<size_t> perm(d);
  for (size_t i = 0; i < d; ++i) perm[i] = i;
  for (size_t i = d; i > 1; --i) std::swap(perm[i - 1], perm[rng() % i]);  // Fisher-Yates
  std::vector<std::vector<double>> simplex{x0};
  for (size_t i = 0; i < d; ++i) {
    std::vector<double> v = x0;
    const double sign = (rng() & 1) ? 1.0 : -1.0;
    double nv = v[perm[i]] + sign * cfg.step;
    if (nv < 0.0 || nv > 1.0) nv = v[perm[i]] - sign * cfg.step;
    v[perm[i]] = std::clamp(nv, 0.0, 1.0);
    simplex.push_back(v);
  }
  std::vector<double> fs;
  for (const auto& e : s.batch(simplex, "simplex")) fs.push_back(e.objective);

  int used = 0;
  auto order = [&] {
    std::vector<size_t> idx(simplex.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return fs[a] < fs[b]; });
    std::vector<std::vector<double>> s2;
    std::vector<double> f2;
    for (size_t i : idx) {
      s2.push_back(simplex[i]);
      f2.push_back(fs[i]);
    }
    simplex.swap(s2);
    fs.swap(f2);
  };
  while (used < cfg.max_evals) {
    order();
    double size = 0.0;
    for (size_t i = 1; i <= d; ++i)
      for (size_t k = 0; k < d; ++k) size = std::max(size, std::abs(simplex[i][k] - simplex[0][k]));
    if (fs[d] - fs[0] <= cfg.f_tol && size <= cfg.x_tol) break;
    if (size <= 1e-12) break;  // collapsed onto a bound
    std::vector<double> c(d, 0.0);
    for (size_t i = 0; i < d; ++i)
      for (size_t k = 0; k < d; ++k) c[k] += simplex[i][k] / static_cast<double>(d);
    auto along = [&](double t) {
      std::vector<double> x(d);
      for (size_t k = 0; k < d; ++k) x[k] = c[k] + t * (c[k] - simplex[d][k]);
      return clamp01(x);
    };
    // The four candidates of one iteration, evaluated together (in parallel); the choice below is
    // the textbook one, so the path does not depend on the speculation.
    const auto ev = s.batch({along(1.0), along(2.0), along(0.5), along(-0.5)}, "nm");
    used += 4;
    const double fr = ev[0].objective, fe = ev[1].objective, foc = ev[2].objective,
                 fic = ev[3].objective;
    auto accept = [&](const Evaluation& e) {
      simplex[d] = e.u;
      fs[d] = e.objective;
    };
    if (fr < fs[0]) {
      accept(fe < fr ? ev[1] : ev[0]);
    } else if (fr < fs[d - 1]) {
      accept(ev[0]);
    } else if (fr < fs[d] && foc <= fr) {
      accept(ev[2]);
    } else if (fr >= fs[d] && fic < fs[d]) {
      accept(ev[3]);
    } else {
      std::vector<std::vector<double>> shrunk;
      for (size_t i = 1; i <= d; ++i) {
        std::vector<double> x(d);
        for (size_t k = 0; k < d; ++k) x[k] = simplex[0][k] + 0.5 * (simplex[i][k] - simplex[0][k]);
        shrunk.push_back(x);
      }
      const auto es = s.batch(shrunk, "nm");
      used += static_cast<int>(d);
      for (size_t i = 1; i <= d; ++i) {
        simplex[i] = es[i - 1].u;
        fs[i] = es[i - 1].objective;
      }
    }
  }
  return s.result();
}

// ---------------------------------------------------------------------------------------------
// Definition file.

TuneDefinition load_tune_definition(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  TuneDefinition def;
  def.path = path;
  def.name = std::filesystem::path(path).stem().string();
  check_keys(root, path, "", {"tune", "objective", "search", "param", "train", "held_out"});
  int algorithm_line = 1;
  if (const auto* t = root["tune"].as_table()) {
    TableReader r(*t, path, "tune");
    def.name = r.string("name", def.name);
    def.search.seed = static_cast<uint64_t>(r.integer("seed", 1));
    def.sensitivity_points = static_cast<int>(r.integer("sensitivity_points", 11));
    def.sensitivity_span = r.number("sensitivity_span", 0.2);
    if (def.sensitivity_points < 3) r.fail("sensitivity_points", "must be at least 3");
    if (r.has("algorithm")) algorithm_line = line_of(*t->get("algorithm"));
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
    if (!t) throw ScenarioError(path, line_of(*params->get(i)), 0, prefix, "expected a table");
    TableReader r(*t, path, prefix);
    ParamSpec p;
    p.key = r.string("key");
    // The tuned filter's keys: the Mahony-EKF's (its Mahony alone takes them too), or
    // Madgwick's and VQF's own.
    const bool mahony_family = def.algorithm == fusion::Algorithm::kMahonyEkf ||
                               def.algorithm == fusion::Algorithm::kMahony;
    const std::string prefix_of_filter = def.algorithm == fusion::Algorithm::kMadgwick ? "madgwick_"
                                         : def.algorithm == fusion::Algorithm::kVqf    ? "vqf_"
                                                                                       : "";
    if (mahony_family && !is_param_key(p.key))
      r.fail("key", "\"" + p.key +
                        "\" is not a numeric [fusion] key (docs/fusion.md: e.g. kp, ki, "
                        "mag_gain_ratio, accel_rejection_angle, ekf_q and ekf_r0 optionally "
                        ".roll/.pitch/.yaw)");
    if (!mahony_family &&
        !(is_filter_param_key(p.key) && p.key.rfind(prefix_of_filter, 0) == 0))
      r.fail("key", "\"" + p.key + "\" is not a numeric key of " +
                        fusion::algorithmName(def.algorithm) + " (e.g. " + prefix_of_filter +
                        (def.algorithm == fusion::Algorithm::kMadgwick ? "beta" : "tau_acc") +
                        "; docs/fusion.md)");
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
      if (!t) throw ScenarioError(path, line_of(*arr->get(i)), 0, prefix, "expected a table");
      TableReader r(*t, path, prefix);
      const int sources = (t->contains("scenario") ? 1 : 0) + (t->contains("log") ? 1 : 0) +
                          (t->contains("trial") ? 1 : 0);
      if (sources == 0)
        throw ScenarioError(path, line_of(*t), 0, prefix,
                            "an entry names a scenario, a log or a shipped trial");
      if (sources > 1) {
        const char* second = t->contains("scenario") && t->contains("log") ? "log" : "trial";
        r.fail(second, "an entry names one of scenario, log and trial, not several");
      }
      if (!t->contains("scenario")) {
        check_keys(*t, path, prefix, {"log", "trial", "format", "weight"});
        LogRef lr;
        if (t->contains("log")) {
          lr.path = resolve_path(r.string("log"), path);
          if (!std::filesystem::is_regular_file(lr.path)) r.fail("log", "no such file: " + lr.path);
          if (t->contains("format")) {
            lr.format_path = resolve_path(r.string("format"), path);
            if (!std::filesystem::is_regular_file(lr.format_path))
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
      check_keys(*t, path, prefix, {"scenario", "seeds"});
      const std::string sc = resolve_path(r.string("scenario"), path);
      if (!std::filesystem::exists(sc)) r.fail("scenario", "no such file: " + sc);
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
  if (def.algorithm != fusion::Algorithm::kMahonyEkf && (!def.train.empty() || !def.held_out.empty()))
    throw ScenarioError(path, algorithm_line, 0, "tune.algorithm",
                        std::string(fusion::algorithmName(def.algorithm)) +
                            " is tuned on logs only: simulated streams replay the Mahony-EKF");
  def.search.start_u.clear();
  for (const auto& p : def.params)
    def.search.start_u.push_back(p.has_initial ? to_unit(p, p.initial) : 0.5);
  return def;
}

// ---------------------------------------------------------------------------------------------
// Streams, [fusion] files, the job.

void apply_fusion_file(const std::string& path, RunConfig& rc) {
  for (auto& node : rc.system.node) read_fusion_file(path, node.firmware.fusion);
}

SensorStream record_scenario_stream(const std::string& scenario_path, std::optional<uint64_t> seed,
                                    const std::string& fusion_file) {
  Scenario sc = load_scenario(scenario_path);
  if (seed) {
    // A seed replaces the scenario's everywhere it was used: chips, and a random motion that
    // had no seed of its own.
    if (auto* m = std::get_if<sim::SmoothRandom>(&sc.truth.motion); m && m->seed == sc.seed)
      m->seed = *seed;
    sc.seed = *seed;
  }
  RunConfig rc = load_run_config(sc);
  rc.system.seed = sc.seed;
  if (!fusion_file.empty()) apply_fusion_file(fusion_file, rc);
  return record_stream(sc, rc);
}

namespace {

uint64_t fnv1a(const std::string& text, uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

std::string journal_fingerprint(const TuneDefinition& def) {
  std::string c = std::string("algorithm ") + fusion::algorithmName(def.algorithm) + "\n";
  for (const ParamSpec& p : def.params)
    c += "param " + p.key + " " + hex(p.min) + " " + hex(p.max) + (p.log ? " log" : "") + "\n";
  const ObjectiveSpec& o = def.objective;
  c += "objective " + std::to_string(static_cast<int>(o.method)) + " " +
       std::to_string(o.node[0]) + std::to_string(o.node[1]) + " " + hex(o.w_total_rms) + " " +
       hex(o.w_heading_rms) + " " + hex(o.w_inclination_rms) + " " + hex(o.w_worst) + " " +
       std::to_string(o.score_every) + "\n";
  for (const auto* set : {&def.train, &def.held_out}) {
    c += "set\n";
    for (const StreamRef& r : *set)
      c += "scenario " + std::to_string(fnv1a(file_text(r.scenario_path))) + " " +
           (r.seed_given ? std::to_string(r.seed) : std::string("own")) + "\n";
  }
  for (const auto* set : {&def.train_logs, &def.held_out_logs}) {
    c += "logs\n";
    for (const LogRef& l : *set)
      c += "log " + std::to_string(fnv1a(file_text(l.path))) + " " +
           std::to_string(fnv1a(l.format_path.empty() ? "" : file_text(l.format_path))) + " " +
           hex(l.weight) + "\n";
  }
  char out[20];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(fnv1a(c)));
  return out;
}

namespace {

// <stem>[_seed<n>]_<FNV-1a of the scenario text>.stream: an edited scenario records anew.
std::string stream_file_name(const StreamRef& r) {
  const uint64_t h = fnv1a(file_text(r.scenario_path));
  char hash[20];
  std::snprintf(hash, sizeof hash, "%08llx", static_cast<unsigned long long>(h & 0xffffffffull));
  std::string name = std::filesystem::path(r.scenario_path).stem().string();
  if (r.seed_given) {
    name += "_seed";
    name += std::to_string(r.seed);
  }
  name += '_';
  name += hash;
  name += ".stream";
  return name;
}

std::vector<SensorStream> streams_for(const std::vector<StreamRef>& refs, const std::string& dir,
                                      int jobs, bool quiet) {
  std::vector<SensorStream> out(refs.size());
  sim::io::prepare_output_dir(dir);
  parallel_for(refs.size(), jobs, [&](size_t i) {
    const std::string file = dir + "/" + stream_file_name(refs[i]);
    if (std::filesystem::exists(file)) {
      out[i] = load_stream(file);
      return;
    }
    if (!quiet) std::fprintf(stderr, "recording %s\n", file.c_str());
    out[i] = record_scenario_stream(
        refs[i].scenario_path,
        refs[i].seed_given ? std::optional<uint64_t>(refs[i].seed) : std::nullopt);
    save_stream(out[i], file);
  });
  return out;
}

NodeParams params_at(const SensorStream& s, const TuneDefinition& def,
                     const std::vector<double>* u) {
  NodeParams p{s.node[0].params, s.node[1].params};
  if (u)
    for (auto& np : p)
      for (size_t i = 0; i < def.params.size(); ++i)
        apply_param(np, def.params[i].key, to_value(def.params[i], (*u)[i]));
  return p;
}

// What the objective needs scored: its method, the quaternion errors, its stride.
StreamScoreOptions score_options(const TuneDefinition& def) {
  StreamScoreOptions so;
  so.method[0] = def.objective.method == kBefore;
  so.method[1] = def.objective.method == kAfter;
  so.euler = false;
  so.score_every = def.objective.score_every;
  return so;
}

// Mahony caches of the streams (all null when the definition tunes a Mahony parameter or the
// option is off), built in parallel.
using Caches = std::vector<std::unique_ptr<MahonyCache>>;
Caches caches_for(const TuneDefinition& def, const std::vector<SensorStream>& streams, bool on,
                  int jobs) {
  Caches out(streams.size());
  if (!on || !tunes_only_ekf(def)) return out;
  parallel_for(streams.size(), jobs, [&](size_t i) {
    out[i] = std::make_unique<MahonyCache>(streams[i], params_at(streams[i], def, nullptr));
  });
  return out;
}

// Per point: the objective (the weighted mean over the scenario streams, weight 1 each, and the
// logs) and the weighted mean metrics as extras, the worst their maximum.
std::vector<Evaluation> evaluate_points(const TuneDefinition& def,
                                        const std::vector<SensorStream>& streams,
                                        const Caches& caches, const std::vector<LogStream>& logs,
                                        const std::vector<const std::vector<double>*>& points,
                                        int jobs) {
  const StreamScoreOptions so = score_options(def);
  const size_t ns = streams.size();
  const size_t nl = logs.size();
  const size_t np = points.size();
  // Packs of up to eight points per stream for the SIMD lanes (batch_eval.hpp), and at least one
  // pack per thread where that leaves four or more points in a pack.
  const size_t threads = thread_count(jobs);
  const size_t packs =
      ns == 0 ? 0
              : std::max({size_t{1}, (np + 7) / 8,
                          std::min((threads + ns - 1) / std::max<size_t>(ns, 1), np / 4)});
  std::vector<StreamMetrics> m(np * ns);
  std::vector<StreamMetrics> ml(np * nl);
  std::vector<LogFilter> log_params(np);
  for (size_t p = 0; p < np; ++p) log_params[p] = log_params_at(def, points[p]);
  // The scenario packs first (the longer tasks), then one task per log and point.
  parallel_for(packs * ns + np * nl, jobs, [&](size_t k) {
    if (k >= packs * ns) {
      const size_t j = k - packs * ns, p = j / nl, l = j % nl;
      ml[p * nl + l] = log_metrics(logs[l].log, log_params[p], def.objective);
      return;
    }
    const size_t pack = k / ns, s = k % ns;
    const size_t begin = pack * np / packs, end = (pack + 1) * np / packs;
    std::vector<NodeParams> params;
    for (size_t p = begin; p < end; ++p) params.push_back(params_at(streams[s], def, points[p]));
    const MahonyCache* cache = s < caches.size() ? caches[s].get() : nullptr;
    const std::vector<StreamScore> scores = evaluate_batch(streams[s], params, so, cache);
    for (size_t p = begin; p < end; ++p)
      m[p * ns + s] = stream_metrics(scores[p - begin], def.objective);
  });
  double total_weight = static_cast<double>(ns);
  for (const auto& l : logs) total_weight += l.weight;
  std::vector<Evaluation> out(points.size());
  for (size_t p = 0; p < points.size(); ++p) {
    StreamMetrics mean;
    double obj = 0.0;
    auto add = [&](const StreamMetrics& x, double w) {
      obj += w * combine(x, def.objective) / total_weight;
      mean.total_rms_deg += w * x.total_rms_deg / total_weight;
      mean.heading_rms_deg += w * x.heading_rms_deg / total_weight;
      mean.inclination_rms_deg += w * x.inclination_rms_deg / total_weight;
      mean.worst_deg = std::max(mean.worst_deg, x.worst_deg);
    };
    for (size_t s = 0; s < ns; ++s) add(m[p * ns + s], 1.0);
    for (size_t l = 0; l < nl; ++l) add(ml[p * nl + l], logs[l].weight);
    if (points[p]) out[p].u = *points[p];
    out[p].objective = std::isfinite(obj) ? obj : kBad;
    out[p].extra = {mean.total_rms_deg, mean.heading_rms_deg, mean.inclination_rms_deg,
                    mean.worst_deg};
  }
  return out;
}

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string trace_csv(const TuneDefinition& def, const std::vector<TraceRow>& rows) {
  std::string s = "index,phase";
  for (const auto& p : def.params) {
    s += ",";
    s += p.key;
  }
  s += ",objective,total_rms_deg,heading_rms_deg,inclination_rms_deg,worst_deg\n";
  for (const auto& r : rows) {
    s += std::to_string(r.index) + "," + r.phase;
    for (size_t i = 0; i < def.params.size(); ++i) {
      s += ",";
      s += fmt(to_value(def.params[i], r.eval.u[i]));
    }
    s += ",";
    s += fmt(r.eval.objective);
    for (double e : r.eval.extra) {
      s += ",";
      s += fmt(e);
    }
    s += "\n";
  }
  return s;
}

}  // namespace

TuneReport run_tune(const TuneDefinition& def, const TuneOptions& opt) {
  const std::string out = opt.out_dir.empty() ? "out/tune/" + def.name : opt.out_dir;
  const std::string stream_dir = opt.stream_dir.empty() ? out + "/streams" : opt.stream_dir;
  sim::io::prepare_output_dir(out);
  const auto train = streams_for(def.train, stream_dir, opt.jobs, opt.quiet);
  const auto held = streams_for(def.held_out, stream_dir, opt.jobs, opt.quiet);
  const Caches train_caches = caches_for(def, train, opt.cache_mahony, opt.jobs);
  const Caches held_caches = caches_for(def, held, opt.cache_mahony, opt.jobs);
  const auto train_logs = load_log_streams(def.train_logs, opt.jobs);
  const auto held_logs = load_log_streams(def.held_out_logs, opt.jobs);

  const std::string definition = journal_fingerprint(def);
  Journal journal(out + "/journal.tsv", definition);
  journal.load();
  for (const auto& dir : opt.merge_dirs) {
    Journal other(dir + "/journal.tsv", definition);
    if (!std::filesystem::exists(dir + "/journal.tsv"))
      throw std::runtime_error(dir + "/journal.tsv: no such journal to merge");
    other.load();
    journal.merge(other);
  }
  journal.save();

  const BatchObjective f = [&](const std::vector<std::vector<double>>& pts) {
    std::vector<const std::vector<double>*> ptrs;
    for (const auto& p : pts) ptrs.push_back(&p);
    return evaluate_points(def, train, train_caches, train_logs, ptrs, opt.jobs);
  };
  const auto write_trace = [&](const SearchResult& r) {
    sim::io::write_file_atomically(out + "/trace.csv", trace_csv(def, r.trace));
  };
  TuneReport rep;
  rep.result = search(static_cast<int>(def.params.size()), f, def.search, &journal, write_trace);
  write_trace(rep.result);
  if (!rep.result.complete) {
    if (!opt.quiet)
      std::printf("shard %d/%d: %zu grid points in %s/journal.tsv (%d evaluated now)\n",
                  def.search.shard_index, def.search.shard_count, rep.result.trace.size(),
                  out.c_str(), rep.result.evaluated);
    return rep;
  }
  const auto& best = rep.result.best;
  for (size_t i = 0; i < def.params.size(); ++i)
    rep.best_values.push_back(to_value(def.params[i], best.u[i]));

  // Sensitivity: one parameter at a time through the optimum, the others held; journaled too.
  std::vector<std::vector<double>> sens;
  std::vector<size_t> sens_dim;
  for (size_t d = 0; d < def.params.size(); ++d) {
    // An interval of the unit cube around the optimum, shifted inside the bounds, plus the
    // optimum itself.
    const double span = def.sensitivity_span;
    const double lo = std::clamp(best.u[d] - span, 0.0, std::max(0.0, 1.0 - 2.0 * span));
    const double hi = std::min(1.0, lo + 2.0 * span);
    std::vector<double> us{best.u[d]};
    for (int k = 0; k < def.sensitivity_points; ++k)
      us.push_back(lo + (hi - lo) * k / (def.sensitivity_points - 1));
    std::sort(us.begin(), us.end());
    us.erase(std::unique(us.begin(), us.end()), us.end());
    for (double x : us) {
      std::vector<double> u = best.u;
      u[d] = x;
      sens.push_back(u);
      sens_dim.push_back(d);
    }
  }
  std::vector<std::vector<double>> todo;
  for (const auto& u : sens)
    if (!journal.find(u)) todo.push_back(u);
  if (!todo.empty()) {
    for (auto& e : f(todo)) {
      journal.add(e);
    }
    journal.save();
  }
  std::string csv =
      "param,value,objective,total_rms_deg,heading_rms_deg,inclination_rms_deg,"
      "worst_deg,is_optimum\n";
  for (size_t i = 0; i < sens.size(); ++i) {
    const Evaluation& e = *journal.find(sens[i]);
    const size_t d = sens_dim[i];
    csv +=
        def.params[d].key + "," + fmt(to_value(def.params[d], sens[i][d])) + "," + fmt(e.objective);
    for (double x : e.extra) {
      csv += ",";
      csv += fmt(x);
    }
    csv += std::string(",") + (sens[i][d] == best.u[d] ? "1" : "0") + "\n";
  }
  sim::io::write_file_atomically(out + "/sensitivity.csv", csv);
  if (opt.plot) {
    // The system interpreter carries python3-matplotlib; a PATH one (pyenv) may not.
    const std::string py =
        std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd = py + " '" + ARMTWIN_SOURCE_DIR +
                            "/experiments/tuning/plot_sensitivity.py' '" + out +
                            "/sensitivity.csv' '" + out + "/sensitivity.png' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0 && !opt.quiet)
      std::fprintf(stderr, "warning: no sensitivity.png (python3-matplotlib missing?)\n");
  }

  // Train and held-out scores, with the streams' own parameters and with the best.
  auto score = [&](const std::vector<SensorStream>& ss, const Caches& cs,
                   const std::vector<LogStream>& ls, const std::vector<double>* u) {
    if (ss.empty() && ls.empty()) return std::nan("");
    return evaluate_points(def, ss, cs, ls, {u}, opt.jobs)[0].objective;
  };
  rep.train_default = score(train, train_caches, train_logs, nullptr);
  rep.train_best = best.objective;
  rep.held_out_default = score(held, held_caches, held_logs, nullptr);
  rep.held_out_best = score(held, held_caches, held_logs, &best.u);

  std::string toml = "# armtwin tune " + def.path + ": best of " +
                     std::to_string(rep.result.trace.size()) + " evaluated points\n";
  const std::string output = def.algorithm == fusion::Algorithm::kMahonyEkf
                                 ? std::string(kMethodKeys[def.objective.method]) + " the EKF"
                                 : std::string(fusion::algorithmName(def.algorithm)) + "'s estimate";
  toml += "# objective (" + output + "): train " +
          fmt(rep.train_best) + " (defaults " + fmt(rep.train_default) + "), held-out " +
          fmt(rep.held_out_best) + " (defaults " + fmt(rep.held_out_default) + ")\n";
  toml += "# paste into a scenario's [fusion] table, or pass with --fusion\n[fusion]\n";
  // The untuned axes of ekf_q and ekf_r0: the first training scenario's, or with logs alone the
  // defaults (so `armtwin log --fusion best.toml` runs the parameters scored here).
  fusion::FilterSettings<float> best_settings = log_params_at(def, &best.u);
  if (!train.empty()) best_settings.mahony_ekf = params_at(train[0], def, &best.u)[0];
  const auto& best_params = best_settings.mahony_ekf;
  if (def.algorithm != fusion::Algorithm::kMahonyEkf)
    toml += std::string("algorithm = \"") + fusion::algorithmName(def.algorithm) + "\"\n";
  std::set<std::string> written;
  for (const auto& p : def.params) {
    if (const FilterKey* fk = find_filter_key(p.key)) {
      if (!written.insert(p.key).second) continue;
      toml += filter_key_toml(*fk, get_filter_param(best_settings, p.key));
      continue;
    }
    std::string base;
    int axis;
    const FusionKey* k = split_key(p.key, base, axis);
    if (!k || !written.insert(base).second) continue;
    fusion::MahonyEkfParams<float> bp = best_params;
    double v[3] = {0, 0, 0};
    if (k->kind == FusionKey::Kind::kVector) {
      for (int i = 0; i < 3; ++i) v[i] = (*k->vector(bp))[i];
    } else {
      v[0] = *k->number(bp);
    }
    toml += fusion_key_toml(*k, v);
  }
  rep.best_file = out + "/best.toml";
  sim::io::write_file_atomically(rep.best_file, toml);

  auto rows = [&](const char* set, const std::vector<SensorStream>& ss, const Caches& cs,
                  const std::vector<LogStream>& ls) {
    for (size_t i = 0; i < ss.size(); ++i) {
      // One stream at a time, with its own cache (made for the stream in `ss`, not for a copy).
      const SensorStream& s = ss[i];
      auto one_score = [&](const std::vector<double>* u) {
        const double v = combine(stream_metrics(evaluate_stream(s, params_at(s, def, u),
                                                                score_options(def), cs[i].get()),
                                                def.objective),
                                 def.objective);
        return std::isfinite(v) ? v : kBad;
      };
      rep.entries.push_back(
          {set, s.scenario, std::to_string(s.seed), one_score(nullptr), one_score(&best.u)});
    }
    std::vector<EntryScore> log_rows(ls.size());
    parallel_for(ls.size() * 2, opt.jobs, [&](size_t k) {
      const LogStream& l = ls[k / 2];
      const double v =
          combine(log_metrics(l.log, log_params_at(def, k % 2 ? &best.u : nullptr), def.objective),
                  def.objective);
      (k % 2 ? log_rows[k / 2].objective_best : log_rows[k / 2].objective_default) = v;
    });
    for (size_t i = 0; i < ls.size(); ++i) {
      log_rows[i].set = set;
      log_rows[i].name = ls[i].name;
      rep.entries.push_back(log_rows[i]);
    }
  };
  rows("train", train, train_caches, train_logs);
  rows("held_out", held, held_caches, held_logs);
  std::string held_csv = "set,scenario,seed,objective_default,objective_best\n";
  for (const auto& e : rep.entries)
    held_csv += e.set + "," + e.name + "," + e.seed + "," + fmt(e.objective_default) + "," +
                fmt(e.objective_best) + "\n";
  sim::io::write_file_atomically(out + "/scores.csv", held_csv);
  if (!opt.quiet) {
    std::printf("tune %s: %zu points (%d evaluated now), best objective %.6g\n", def.name.c_str(),
                rep.result.trace.size(), rep.result.evaluated, rep.train_best);
    for (size_t i = 0; i < def.params.size(); ++i)
      std::printf("  %-18s %.6g\n", def.params[i].key.c_str(), rep.best_values[i]);
    std::printf("  train:    %.6g (defaults %.6g)\n", rep.train_best, rep.train_default);
    if (!held.empty() || !held_logs.empty())
      std::printf("  held-out: %.6g (defaults %.6g)%s\n", rep.held_out_best, rep.held_out_default,
                  rep.held_out_best > rep.held_out_default
                      ? "  <- worse than the defaults on held-out data: over-fitting"
                      : "");
    for (const auto& e : rep.entries)
      std::printf("    %-8s %-40s %.6g (defaults %.6g)\n", e.set == "train" ? "train" : "held-out",
                  (e.seed.empty() ? e.name : e.name + " seed " + e.seed).c_str(), e.objective_best,
                  e.objective_default);
    std::printf("wrote %s, trace.csv, sensitivity.csv/.png, scores.csv, journal.tsv in %s\n",
                rep.best_file.c_str(), out.c_str());
  }
  return rep;
}

}  // namespace armtwin::experiments::tuning
