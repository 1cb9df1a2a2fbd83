#include "experiments/suite/ekf_sweep.hpp"

#include "experiments/suite/text.hpp"

#include "experiments/runner/parallel.hpp"
#include "experiments/scoring/rig_moves.hpp"
#include "experiments/tuning/tuner.hpp"

#include "sim/io/text_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>

namespace armtwin::experiments::suite {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// The exercised angle of both nodes by both methods per tick; NaN where a node did not update.
struct AxisSeries {
  std::array<std::array<std::vector<double>, 2>, 2> est;  // [node][method]
};

void replay_axis(const SensorStream& s, const std::array<fusion::MahonyEkfParams<float>, 2>& params,
                 const MahonyCache& cache, AxisSeries& out) {
  const int axis = s.rig_axis;
  for (int n = 0; n < 2; ++n)
    for (int m = 0; m < 2; ++m)
      out.est[n][m].assign(s.ticks(), std::numeric_limits<double>::quiet_NaN());
  for (int n = 0; n < 2; ++n) {
    auto& e = out.est[n];
    replay_stream(
        s, n, params[n],
        [&](size_t k, const ReplayOutput& o) {
          e[kBefore][k] = o.rpy_rad[kBefore][axis];
          e[kAfter][k] = o.rpy_rad[kAfter][axis];
        },
        &cache);
  }
}

// The runner's rig scores of one replay: moves from the commanded angle, the window's error std.
std::array<EkfSweepFigures, 2> figures(const SensorStream& s, const AxisSeries& a, double band) {
  RigMoveTracker tracker(band);
  const int axis = s.rig_axis;
  std::array<std::array<RunningStats, 2>, 2> err;  // [node][method]
  for (size_t k = 0; k < s.ticks(); ++k) {
    std::array<std::array<double, 2>, 2> est{};
    bool all = true;
    for (int n = 0; n < 2; ++n)
      for (int m = 0; m < 2; ++m) {
        est[n][m] = a.est[n][m][k];
        all = all && std::isfinite(est[n][m]);
      }
    if (!all) continue;  // as the runner: scored once both nodes run
    tracker.add(s.t_s[k], s.rig_command_rad[k], s.rig_angle_rad[k],
                {s.node[0].truth[k].rpy_rad[axis], s.node[1].truth[k].rpy_rad[axis]}, est);
    if (!s.window.contains(s.t_s[k])) continue;
    for (int n = 0; n < 2; ++n)
      for (int m = 0; m < 2; ++m)
        err[n][m].add(wrap_pi(est[n][m] - s.node[n].truth[k].rpy_rad[axis]));
  }
  const std::vector<RigMove> moves = tracker.finish();
  std::array<EkfSweepFigures, 2> f{};
  for (int m = 0; m < 2; ++m) {
    for (int n = 0; n < 2; ++n) {
      const RigMoveSummary sum = summarize_rig_moves(moves, n, m);
      f[m].overshoot_deg += sum.overshoot_mean_rad * kRadToDeg / 2.0;
      f[m].offset_deg += sum.offset_mean_abs_rad * kRadToDeg / 2.0;
      f[m].std_deg += err[n][m].stddev() * kRadToDeg / 2.0;
    }
  }
  return f;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// The default parameters are floats; the grid's values doubles.
bool near(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::abs(b);
}

}  // namespace

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd r;
  r.n = static_cast<int>(v.size());
  if (v.empty()) return r;
  double sum = 0.0;
  for (double x : v) sum += x;
  r.mean = sum / r.n;
  if (r.n > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - r.mean) * (x - r.mean);
    r.std = std::sqrt(ss / (r.n - 1));
  }
  return r;
}

EkfSweepStream sweep_stream(const SensorStream& s, const std::string& point,
                            const EkfSweepParams& p) {
  if (p.r0_rad2.empty() || p.q_rad2_s.empty())
    throw std::invalid_argument("sweep_stream: the grid is empty");
  if (s.rig_axis < 0 || s.rig_command_rad.size() != s.ticks() ||
      s.rig_angle_rad.size() != s.ticks())
    throw std::invalid_argument("sweep_stream: stream '" + s.scenario + "' is not of a rig run");
  EkfSweepStream out;
  out.point = point;
  out.seed = s.seed;
  out.default_r0_rad2 = s.node[0].params.ekf.r0_rad2[0];
  out.default_q_rad2_s = s.node[0].params.ekf.q_rad2_s[0];
  // Mahony's half once, then every cell's EKF on it.
  const std::array<fusion::MahonyEkfParams<float>, 2> base{s.node[0].params, s.node[1].params};
  const MahonyCache cache(s, base);
  AxisSeries series;
  for (double r0 : p.r0_rad2)
    for (double q : p.q_rad2_s) {
      auto params = base;
      for (auto& np : params) {
        np.ekf.r0_rad2.setConstant(static_cast<float>(r0));
        np.ekf.q_rad2_s.setConstant(static_cast<float>(q));
      }
      replay_axis(s, params, cache, series);
      const auto f = figures(s, series, p.settle_band_rad);
      if (out.after.empty()) out.before = f[kBefore];
      out.after.push_back(f[kAfter]);
    }
  return out;
}

EkfSweepResult collect_ekf_sweep(std::vector<EkfSweepStream> streams, const EkfSweepParams& p,
                                 double default_r0_rad2, double default_q_rad2_s) {
  EkfSweepResult r;
  r.default_r0_rad2 = default_r0_rad2;
  r.default_q_rad2_s = default_q_rad2_s;
  const size_t cells = p.r0_rad2.size() * p.q_rad2_s.size();
  for (const EkfSweepStream& s : streams)
    if (s.after.size() != cells)
      throw std::invalid_argument("collect_ekf_sweep: stream '" + s.point +
                                  "' was swept on another grid");
  for (double r0 : p.r0_rad2)
    for (double q : p.q_rad2_s) {
      EkfSweepCell c;
      c.r0_rad2 = r0;
      c.q_rad2_s = q;
      const size_t k = r.cells.size();
      for (const EkfSweepStream& s : streams) c.after.push_back(s.after[k]);
      r.cells.push_back(std::move(c));
    }
  r.streams = std::move(streams);
  return r;
}

EkfSweepResult run_ekf_sweep(const std::vector<const SensorStream*>& streams,
                             const std::vector<std::string>& points, const EkfSweepParams& p) {
  if (points.size() != streams.size())
    throw std::invalid_argument("run_ekf_sweep: one point name per stream");
  std::vector<EkfSweepStream> swept(streams.size());
  parallel_for(streams.size(), p.jobs,
               [&](size_t i) { swept[i] = sweep_stream(*streams[i], points[i], p); });
  const double r0 = swept.empty() ? 0.0 : swept[0].default_r0_rad2;
  const double q = swept.empty() ? 0.0 : swept[0].default_q_rad2_s;
  return collect_ekf_sweep(std::move(swept), p, r0, q);
}

nlohmann::json write_ekf_sweep(const EkfSweepResult& r, const std::string& dir) {
  sim::io::prepare_output_dir(dir);
  auto column = [&](auto get, const std::vector<EkfSweepFigures>* after) {
    std::vector<double> v;
    for (size_t i = 0; i < r.streams.size(); ++i)
      v.push_back(after ? get((*after)[i]) : get(r.streams[i].before));
    return v;
  };
  auto diff = [&](auto get, const std::vector<EkfSweepFigures>& after) {
    std::vector<double> v;
    for (size_t i = 0; i < r.streams.size(); ++i)
      v.push_back(get(after[i]) - get(r.streams[i].before));
    return v;
  };
  const auto over = [](const EkfSweepFigures& f) { return f.overshoot_deg; };
  const auto sd = [](const EkfSweepFigures& f) { return f.std_deg; };
  const auto off = [](const EkfSweepFigures& f) { return f.offset_deg; };
  // Lower beyond the seed spread: the mean paired difference is below zero by more than twice
  // its standard error.
  auto lowers = [](const MeanStd& d) {
    return d.n > 1 && d.mean < -2.0 * d.std / std::sqrt(static_cast<double>(d.n));
  };
  auto raises = [](const MeanStd& d) {
    return d.n > 1 && d.mean > 2.0 * d.std / std::sqrt(static_cast<double>(d.n));
  };

  const MeanStd over_b = mean_std(column(over, nullptr));
  const MeanStd sd_b = mean_std(column(sd, nullptr));
  const MeanStd off_b = mean_std(column(off, nullptr));
  nlohmann::json j;
  j["streams"] = r.streams.size();
  j["default"] = {{"r0_rad2", r.default_r0_rad2}, {"q_rad2_s", r.default_q_rad2_s}};
  j["before"] = {{"overshoot_deg", {over_b.mean, over_b.std}},
                 {"std_deg", {sd_b.mean, sd_b.std}},
                 {"offset_deg", {off_b.mean, off_b.std}}};
  j["cells"] = nlohmann::json::array();

  sim::io::AtomicFile csv(dir + "/ekf_sweep.csv");
  std::fputs(
      "r0_rad2,q_rad2_s,overshoot_before_deg,overshoot_after_deg,overshoot_after_std_deg,"
      "overshoot_change_deg,overshoot_change_std_deg,std_before_deg,std_after_deg,"
      "std_after_std_deg,std_change_deg,std_change_std_deg,offset_before_deg,offset_after_deg,"
      "ekf_lowers_overshoot,ekf_lowers_std\n",
      csv.get());
  std::string md =
      "| R (ekf_r0) [rad²] | Q (ekf_q) [rad²/s] | overshoot after [°] | change [°] | error std "
      "after [°] | change [°] | offset after [°] | EKF lowers overshoot / std |\n"
      "|---|---|---|---|---|---|---|---|\n";
  int n_lower_both = 0, n_lower_over = 0, n_lower_sd = 0, n_raise_any = 0;
  for (const EkfSweepCell& c : r.cells) {
    const MeanStd oa = mean_std(column(over, &c.after));
    const MeanStd sa = mean_std(column(sd, &c.after));
    const MeanStd fa = mean_std(column(off, &c.after));
    const MeanStd od = mean_std(diff(over, c.after));
    const MeanStd sdd = mean_std(diff(sd, c.after));
    const bool lo = lowers(od), ls = lowers(sdd);
    n_lower_over += lo;
    n_lower_sd += ls;
    n_lower_both += lo && ls;
    n_raise_any += raises(od) || raises(sdd);
    std::fprintf(csv.get(), "%s,%s,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%d\n",
                 num(c.r0_rad2).c_str(), num(c.q_rad2_s).c_str(), over_b.mean, oa.mean, oa.std,
                 od.mean, od.std, sd_b.mean, sa.mean, sa.std, sdd.mean, sdd.std, off_b.mean,
                 fa.mean, lo ? 1 : 0, ls ? 1 : 0);
    const bool is_default =
        near(c.r0_rad2, r.default_r0_rad2) && near(c.q_rad2_s, r.default_q_rad2_s);
    md += "| " + num(c.r0_rad2) + (is_default ? " (default)" : "") + " | " +
          num(c.q_rad2_s) + " | " + fixed(oa.mean, 3) + " ± " + fixed(oa.std, 3) + " | " +
          fixed(od.mean, 3) + " ± " + fixed(od.std, 3) + " | " + fixed(sa.mean, 4) + " ± " +
          fixed(sa.std, 4) + " | " + fixed(sdd.mean, 4) + " ± " + fixed(sdd.std, 4) + " | " +
          fixed(fa.mean, 3) + " | " + (lo ? "yes" : "no") + " / " + (ls ? "yes" : "no") + " |\n";
    j["cells"].push_back({{"r0_rad2", c.r0_rad2},
                          {"q_rad2_s", c.q_rad2_s},
                          {"overshoot_after_deg", {oa.mean, oa.std}},
                          {"overshoot_change_deg", {od.mean, od.std}},
                          {"std_after_deg", {sa.mean, sa.std}},
                          {"std_change_deg", {sdd.mean, sdd.std}},
                          {"offset_after_deg", {fa.mean, fa.std}},
                          {"lowers_overshoot", lo},
                          {"lowers_std", ls},
                          {"raises_overshoot", raises(od)},
                          {"raises_std", raises(sdd)},
                          {"default", is_default}});
  }
  csv.commit();
  j["cells_lowering_overshoot"] = n_lower_over;
  j["cells_lowering_std"] = n_lower_sd;
  j["cells_lowering_both"] = n_lower_both;
  j["cells_raising_either"] = n_raise_any;
  j["cells_total"] = r.cells.size();
  const std::string head =
      "Before (Mahony, the same in every cell): overshoot " + fixed(over_b.mean, 3) + " ± " +
      fixed(over_b.std, 3) + "°, error std " + fixed(sd_b.mean, 4) + " ± " + fixed(sd_b.std, 4) +
      "°, offset " + fixed(off_b.mean, 3) + "° (mean ± std over " +
      std::to_string(r.streams.size()) + " rig runs).\n\n";
  j["statement"] = ekf_sweep_statement(j);
  sim::io::write_file_atomically(dir + "/ekf_sweep.md",
                                 head + j["statement"].get<std::string>() + "\n\n" + md);
  j["markdown"] = head + md;
  return j;
}

std::string ekf_sweep_statement(const nlohmann::json& j) {
  // The cells by the ratio Q / R, which alone sets the steady gain of a filter with H = I.
  struct Range {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    int n = 0;
    void add(double v) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      ++n;
    }
    std::string text() const {
      if (n == 0) return "none";
      return lo == hi ? "Q/R = " + num(lo) + " /s" : "Q/R from " + num(lo) + " to " + num(hi) + " /s";
    }
  };
  Range lowers_std, lowers_over, raises_over, raises_std;
  std::string at_default;
  int trade_off = 0;  // cells lowering the noise while raising the overshoot
  // Largest difference of the after figures between cells of one Q/R [deg].
  std::map<long long, std::pair<double, double>> by_ratio;
  double ratio_spread = 0.0;
  int shared_ratio = 0;
  for (const auto& c : j["cells"]) {
    const double ratio = c["q_rad2_s"].get<double>() / c["r0_rad2"].get<double>();
    const long long key = std::llround(std::log10(ratio) * 1e6);
    const double oa = c["overshoot_after_deg"][0].get<double>();
    const double sa = c["std_after_deg"][0].get<double>();
    if (auto it = by_ratio.find(key); it != by_ratio.end()) {
      ++shared_ratio;
      ratio_spread = std::max({ratio_spread, std::abs(it->second.first - oa),
                               std::abs(it->second.second - sa)});
    } else {
      by_ratio[key] = {oa, sa};
    }
    if (c["lowers_std"].get<bool>() && c["raises_overshoot"].get<bool>()) ++trade_off;
    if (c["lowers_std"].get<bool>()) lowers_std.add(ratio);
    if (c["lowers_overshoot"].get<bool>()) lowers_over.add(ratio);
    if (c["raises_overshoot"].get<bool>()) raises_over.add(ratio);
    if (c["raises_std"].get<bool>()) raises_std.add(ratio);
    if (c["default"].get<bool>()) {
      const auto& od = c["overshoot_change_deg"];
      const auto& sd = c["std_change_deg"];
      auto verdict = [](const char* what, bool lower, bool raise) {
        return std::string(lower   ? "lowers " + std::string(what) + " beyond the seed spread"
                           : raise ? "raises " + std::string(what) + " beyond the seed spread"
                                   : "changes " + std::string(what) +
                                         " by less than the seed spread");
      };
      at_default = "At the shipped R and Q the EKF " +
                   verdict("the error std", c["lowers_std"].get<bool>(),
                           c["raises_std"].get<bool>()) +
                   " (change " + fixed(sd[0].get<double>(), 4) + " ± " +
                   fixed(sd[1].get<double>(), 4) + "°) and " +
                   verdict("the overshoot", c["lowers_overshoot"].get<bool>(),
                           c["raises_overshoot"].get<bool>()) +
                   " (change " + fixed(od[0].get<double>(), 3) + " ± " +
                   fixed(od[1].get<double>(), 3) + "°). ";
    }
  }
  const int total = j["cells_total"].get<int>();
  return at_default + "Over the grid of " + std::to_string(total) +
         " (R, Q) cells it lowers the error std beyond the seed spread in " +
         std::to_string(lowers_std.n) + " (" + lowers_std.text() + ") and raises it in " +
         std::to_string(raises_std.n) + "; it lowers the overshoot in " +
         std::to_string(lowers_over.n) + " (" + lowers_over.text() + ") and raises it in " +
         std::to_string(raises_over.n) + " (" + raises_over.text() +
         ")." +
         (shared_ratio > 0
              ? " Cells of the same Q/R differ by at most " + fixed(ratio_spread, 4) +
                    "°: with H = I and Mahony's angles as its measurement the EKF acts as a "
                    "smoother of Mahony's output whose steady gain only Q/R sets."
              : std::string()) +
         (trade_off > 0 ? " In " + std::to_string(trade_off) +
                              " cells it lowers the noise while raising the overshoot: the two "
                              "ask for opposite gains."
                        : std::string());
}

}  // namespace armtwin::experiments::suite
