// The stepper rig (Figs. 6-7): noise, overshoot and offset of the exercised angle, before and
// after the EKF, against the paper's claims.
#include "experiments/suite/tables_common.hpp"

#include <algorithm>
#include <cmath>

namespace armtwin::experiments::suite::detail {

ExperimentTables rig_tables(const SuiteDefinition& def, size_t ei,
                            const std::vector<SuiteRun>& runs) {
  const Experiment& e = def.experiments.at(ei);
  ExperimentTables out = tables_of(
      ei,
      "The stepper rig turns the platform with both nodes back and forth through 30 deg about "
      "one axis of W per point. Ours: the standard deviation (and variance) of the error of "
      "the exercised angle in the scoring window (the paper's steady window, 10-15 s); after "
      "each commanded move, each estimate's overshoot (the transient past its own settled "
      "value, the mean over the last quarter of the hold) and its static offset (settled value "
      "- true final angle), mean and worst over the moves (docs/metrics.md). The paper "
      "(Figs. 6-7) gives no numbers: Mahony alone overshoots, after the EKF the overshoot is "
      "gone and the variance is lower.");
  Table t;
  t.id = e.id;
  t.title = "Figs. 6-7, stepper rig: noise, overshoot and offset of the exercised angle";
  t.caption =
      "deg, deg^2; ours = mean ± std over seeds of each run's figure over its moves; offset "
      "(mean) = mean |offset|, offset (worst) = the offset of largest magnitude, signed";
  t.columns = {"rig axis",
               "node",
               "paper",
               "err std before",
               "err std after",
               "err variance before",
               "err variance after",
               "overshoot before (mean)",
               "overshoot after (mean)",
               "overshoot before (worst)",
               "overshoot after (worst)",
               "offset before (mean)",
               "offset after (mean)",
               "offset before (worst)",
               "offset after (worst)",
               "true overshoot (worst)",
               "moves"};
  t.unit = "deg";
  t.column_units = {{5, "deg^2"}, {6, "deg^2"}, {16, ""}};
  LinePlot pl;
  pl.png = "plots/" + e.id + "_summary.png";
  pl.title = "Stepper rig: worst overshoot of the exercised angle";
  pl.xlabel = "rig axis / node";
  pl.ylabel = "overshoot past the settled value [deg]";
  std::vector<Cell> ob, oa;
  for (size_t p = 0; p < e.points.size(); ++p) {
    const auto rs = point_runs(runs, ei, p);
    if (rs.empty()) continue;
    const int ax = std::max(0, rs[0]->result.rig_axis);
    const ErrorSources sources = point_sources(def, ei, p);
    for (int n = 0; n < 2; ++n) {
      std::vector<Cell> row = {Cell::of_text(e.points[p].label + " (" + kAngleKeys[ax] + ")"),
                               Cell::of_text(node_name(n)),
                               Cell::of_text("overshoot before, none after; lower variance after")};
      for (int m = 0; m < 2; ++m)
        row.push_back(Cell::of_values(
            collect(rs,
                    [&](const SuiteRun& r) { return deg(r.result.node[n][m].rpy[ax].stddev()); }),
            3));
      for (int m = 0; m < 2; ++m)
        row.push_back(Cell::of_values(collect(rs,
                                              [&](const SuiteRun& r) {
                                                const double s =
                                                    deg(r.result.node[n][m].rpy[ax].stddev());
                                                return s * s;
                                              }),
                                      4));
      const auto summary = [&](const SuiteRun& r, int m) {
        return summarize_rig_moves(r.result.rig_moves, n, m);
      };
      for (int m = 0; m < 2; ++m)
        row.push_back(Cell::of_values(
            collect(rs, [&](const SuiteRun& r) { return deg(summary(r, m).overshoot_mean_rad); })));
      for (int m = 0; m < 2; ++m) {
        row.push_back(Cell::of_values(
            collect(rs, [&](const SuiteRun& r) { return deg(summary(r, m).overshoot_max_rad); })));
        (m == 0 ? ob : oa).push_back(row.back());
      }
      for (int m = 0; m < 2; ++m)
        row.push_back(Cell::of_values(collect(
            rs, [&](const SuiteRun& r) { return deg(summary(r, m).offset_mean_abs_rad); })));
      for (int m = 0; m < 2; ++m)
        row.push_back(Cell::of_values(
            collect(rs, [&](const SuiteRun& r) { return deg(summary(r, m).offset_worst_rad); })));
      row.push_back(Cell::of_values(collect(rs, [&](const SuiteRun& r) {
        double w = 0.0;
        for (const auto& mv : r.result.rig_moves) w = std::max(w, mv.truth_overshoot_rad);
        return deg(w);
      })));
      row.push_back(Cell::of_values(collect(rs,
                                            [&](const SuiteRun& r) {
                                              return static_cast<double>(r.result.rig_moves.size());
                                            }),
                                    0));
      // The paper's claims, checked: after lower than before in overshoot and in noise.
      for (const size_t col : {size_t{10}, size_t{4}}) {
        PaperComparison c = comparison(t, row[0].text + ", " + row[1].text, col, e.kind,
                                       Claim::kLowerAfter, row[col], NAN, sources);
        c.other_mean = row[col - 1].mean;
        c.other_std = row[col - 1].std;
        c.quantity = col == 10 ? "worst overshoot" : "error std";
        c.digits = 3;
        add_run_facts(c, rs, n, kAfter, ax);
        t.comparisons.push_back(c);
      }
      t.rows.push_back(row);
      pl.x.push_back(static_cast<double>(pl.x.size()));
      pl.xticklabels.push_back(std::string(kAngleKeys[ax]) + "\n" + node_name(n));
    }
  }
  pl.series.push_back(series_of("before (Mahony)", "o--", ob));
  pl.series.push_back(series_of("after (Mahony-EKF)", "s-", oa));
  out.tables.push_back(t);
  out.plots.push_back(pl);
  const Table& first = out.tables[0];
  out.headline =
      "paper: overshoot before, none after, lower variance after; ours (mean over axes "
      "and nodes): worst overshoot " +
      fixed(mean_of(column_means(first, 9)), 2) + " -> " +
      fixed(mean_of(column_means(first, 10)), 2) + " deg, error std " +
      fixed(mean_of(column_means(first, 3)), 3) + " -> " +
      fixed(mean_of(column_means(first, 4)), 3) + " deg (before -> after)";
  return out;
}

}  // namespace armtwin::experiments::suite::detail
