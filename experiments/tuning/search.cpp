#include "experiments/tuning/search.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

namespace armtwin::experiments::tuning {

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
        if (!std::isfinite(got[m].objective)) got[m].objective = kBadObjective;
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

}  // namespace armtwin::experiments::tuning
