// The goniometer holds (Tables 2-7): the measured angle per set angle and node in the paper's
// convention, before and after, beside the paper's.
#include "experiments/suite/tables_common.hpp"

#include <cmath>

namespace armtwin::experiments::suite::detail {

ExperimentTables goniometer_tables(const SuiteDefinition& def, size_t ei,
                                   const std::vector<SuiteRun>& runs,
                                   std::vector<std::string>& notes) {
  const Experiment& e = def.experiments.at(ei);
  const char* ang = kAngleKeys[e.angle];
  ExperimentTables out = tables_of(
      ei, std::string("Each point holds the arm still at a set angle. Ours: the mean estimated ") +
              ang + " in the scoring window (mean true " + ang +
              " + mean error), in the paper's convention: paper value = " +
              (e.sign < 0 ? "-" : "") + "(our z-y-x Euler " + ang +
              " of the node's q_WS), unwrapped to lie within 180 deg of the set angle. 'true' is "
              "the simulated pose's own angle, which equals the set angle up to the node's mount.");
  const std::array<int, 2> tn = paper_goniometer_tables(e.angle);
  const std::string tb = "Table " + std::to_string(tn[0]);
  const std::string ta = "Table " + std::to_string(tn[1]);
  for (int n : {1, 0}) {
    Table t;
    t.id = e.id + "_" + kNodeKeys[n];
    t.title = "Tables " + std::to_string(tn[0]) + " and " + std::to_string(tn[1]) + ", " + ang +
              ", " + node_name(n) + ": measured value [deg] before (" + tb + ") / after (" + ta +
              ") correction";
    t.caption = "ours = mean ± std over seeds";
    t.columns = {"set angle",
                 "paper before (" + tb + ")",
                 "paper after (" + ta + ")",
                 "ours before",
                 "ours after",
                 "true (ours)",
                 "point"};
    t.unit = "deg";
    t.column_units[6] = "";
    LinePlot pl;
    pl.png = "plots/" + t.id + ".png";
    pl.title = std::string("Goniometer ") + ang + ", " + node_name(n) + ": measured - set";
    pl.xlabel = "set angle [deg]";
    pl.ylabel = "measured - set [deg]";
    std::vector<Cell> pb, pa, ob, oa;
    for (size_t p = 0; p < e.points.size(); ++p) {
      const GonioRead& g = e.points[p].read[static_cast<size_t>(n)];
      if (!g.used) continue;
      const auto rs = point_runs(runs, ei, p);
      auto paper_conv = [&](double rad) {
        const double v = e.sign * deg(rad);
        return g.set_deg + wrap180(v - g.set_deg);
      };
      std::vector<Cell> row = {Cell::of_value(g.set_deg, 0), Cell::of_value(g.paper_before_deg),
                               Cell::of_value(g.paper_after_deg)};
      for (int m = 0; m < 2; ++m)
        row.push_back(Cell::of_values(collect(rs, [&](const SuiteRun& r) {
          return paper_conv(r.truth_mean_rad[n][e.angle] + r.result.node[n][m].rpy[e.angle].mean());
        })));
      const Cell truth = Cell::of_values(collect(
          rs, [&](const SuiteRun& r) { return paper_conv(r.truth_mean_rad[n][e.angle]); }));
      row.push_back(truth);
      const ErrorSources sources = point_sources(def, ei, p);
      for (int m = 0; m < 2; ++m) {
        PaperComparison c = comparison(t, e.points[p].label, static_cast<size_t>(3 + m), e.kind,
                                       Claim::kValue, row[static_cast<size_t>(3 + m)],
                                       row[static_cast<size_t>(1 + m)].mean, sources);
        add_run_facts(c, rs, n, m, e.angle);
        c.misalignment_mean_deg *= e.sign;  // in the paper's convention, as the value
        c.quantity = "measured value";
        c.reference = g.set_deg;
        c.other_mean = row[static_cast<size_t>(4 - m)].mean;
        c.other_std = row[static_cast<size_t>(4 - m)].std;
        c.paper_other = row[static_cast<size_t>(2 - m)].mean;
        t.comparisons.push_back(c);
      }
      row.push_back(Cell::of_text(e.points[p].label));
      if (std::abs(truth.mean - g.set_deg) > 2.0)
        notes.push_back(e.id + ", " + node_name(n) + ", point '" + e.points[p].label +
                        "': the simulated pose gives " + fixed(truth.mean, 2) +
                        " deg, not the set " + fixed(g.set_deg, 0) +
                        " deg (check the point's joints and the sign)");
      t.rows.push_back(row);
      pl.x.push_back(g.set_deg);
      auto minus_set = [&](const Cell& c) {
        Cell d = c;
        d.mean -= g.set_deg;
        return d;
      };
      pb.push_back(minus_set(row[1]));
      pa.push_back(minus_set(row[2]));
      ob.push_back(minus_set(row[3]));
      oa.push_back(minus_set(row[4]));
    }
    if (t.rows.empty()) continue;
    pl.series.push_back(series_of("paper before", "kv:", pb));
    pl.series.push_back(series_of("paper after", "k^:", pa));
    pl.series.push_back(series_of("ours before (Mahony)", "o--", ob));
    pl.series.push_back(series_of("ours after (Mahony-EKF)", "s-", oa));
    out.tables.push_back(t);
    out.plots.push_back(pl);
  }
  if (out.tables.empty()) return out;
  std::vector<double> d[4];  // |value - set|: paper before, after, ours before, after
  for (const auto& tb : out.tables)
    for (const auto& r : tb.rows)
      for (int k = 0; k < 4; ++k)
        if (r[static_cast<size_t>(k + 1)].numeric)
          d[k].push_back(std::abs(r[static_cast<size_t>(k + 1)].mean - r[0].mean));
  out.headline = "mean |measured - set|: paper " + fixed(mean_of(d[0]), 2) + " -> " +
                 fixed(mean_of(d[1]), 2) + " deg, ours " + fixed(mean_of(d[2]), 2) + " -> " +
                 fixed(mean_of(d[3]), 2) + " deg (before -> after)";
  return out;
}

}  // namespace armtwin::experiments::suite::detail
