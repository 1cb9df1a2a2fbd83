// Elbow bending (Table 1): the offset angle per rate beside the paper's, and the same runs on the
// quaternion split.
#include "experiments/suite/tables_common.hpp"

namespace armtwin::experiments::suite::detail {

ExperimentTables elbow_tables(const SuiteDefinition& def, size_t ei,
                              const std::vector<SuiteRun>& runs) {
  const Experiment& e = def.experiments.at(ei);
  ExperimentTables out = tables_of(
      ei,
      "The elbow bends at a constant rate with the upper arm level. Ours: the offset angle is "
      "taken as the RMS error of each node's Euler angle (estimate - truth) over the run "
      "(holds included, after calibration). The paper's Table 1 beside ours, after correction "
      "(Mahony-EKF) and before (Mahony alone).");
  Table t;
  t.id = e.id;
  t.title = "Table 1: offset angle [deg] at each elbow bending rate";
  t.caption = "ours = RMS error, mean ± std over seeds";
  t.columns = {"angle"};
  t.unit = "deg";
  for (const auto& p : e.points) {
    t.columns.push_back(p.label + " paper");
    t.columns.push_back(p.label + " ours after");
    t.columns.push_back(p.label + " ours before");
  }
  std::vector<ErrorSources> sources;
  for (size_t p = 0; p < e.points.size(); ++p) sources.push_back(point_sources(def, ei, p));
  const int order[6][2] = {{1, 1}, {0, 1}, {1, 2}, {0, 2}, {1, 0}, {0, 0}};  // [node, angle]
  for (const auto& na : order) {
    const int n = na[0], a = na[1];
    std::vector<Cell> row = {
        Cell::of_text(std::string(n == 1 ? "forearm " : "upper-arm ") + kAngleKeys[a])};
    LinePlot pl;
    std::vector<Cell> paper, after, before;
    for (size_t p = 0; p < e.points.size(); ++p) {
      const auto rs = point_runs(runs, ei, p);
      const auto& pv = e.paper[n][a];
      paper.push_back(p < pv.size() ? Cell::of_value(pv[p]) : Cell::of_text("-"));
      after.push_back(Cell::of_values(
          collect(rs, [&](const SuiteRun& r) { return deg(r.result.node[n][1].rpy[a].rms()); })));
      before.push_back(Cell::of_values(
          collect(rs, [&](const SuiteRun& r) { return deg(r.result.node[n][0].rpy[a].rms()); })));
      row.push_back(paper.back());
      row.push_back(after.back());
      row.push_back(before.back());
      if (paper.back().numeric) {
        PaperComparison c = comparison(t, row[0].text, row.size() - 2, e.kind, Claim::kValue,
                                       after.back(), paper.back().mean, sources[p]);
        add_run_facts(c, rs, n, kAfter, a);
        c.quantity = "offset angle";
        t.comparisons.push_back(c);
      }
    }
    t.rows.push_back(row);
    pl.png = "plots/" + e.id + "_" + (n == 1 ? "forearm_" : "upper_arm_") + kAngleKeys[a] + ".png";
    pl.title = std::string("Table 1: ") + (n == 1 ? "forearm " : "upper-arm ") + kAngleKeys[a];
    pl.xlabel = "elbow rate";
    pl.ylabel = "offset angle [deg]";
    for (size_t p = 0; p < e.points.size(); ++p) {
      pl.x.push_back(static_cast<double>(p));
      pl.xticklabels.push_back(e.points[p].label);
    }
    pl.series.push_back(series_of("paper (after)", "k^:", paper));
    pl.series.push_back(series_of("ours before (Mahony)", "o--", before));
    pl.series.push_back(series_of("ours after (Mahony-EKF)", "s-", after));
    out.plots.push_back(pl);
  }
  out.tables.push_back(t);
  // The same runs on the quaternion split, which has no Euler singularity: where Table 1's
  // roll and yaw are large near -80 deg of forearm pitch, these show whether the estimate is.
  Table q;
  q.id = e.id + "_split";
  q.title = "Table 1, quaternion split: total, heading and inclination error [deg]";
  q.caption =
      "RMS over the run of the rotation between estimate and truth (BROAD split: heading = "
      "about the world's vertical, inclination = the rest); ours = mean ± std over seeds; the "
      "paper gives no such figure";
  q.columns = {"node", "error"};
  q.unit = "deg";
  for (const auto& p : e.points) {
    q.columns.push_back(p.label + " after");
    q.columns.push_back(p.label + " before");
  }
  for (int n : {1, 0})
    for (int part = 0; part < 3; ++part) {
      const char* parts[3] = {"total", "heading", "inclination"};
      std::vector<Cell> row = {Cell::of_text(node_name(n)), Cell::of_text(parts[part])};
      for (size_t p = 0; p < e.points.size(); ++p) {
        const auto rs = point_runs(runs, ei, p);
        for (int m : {1, 0})
          row.push_back(Cell::of_values(collect(rs, [&](const SuiteRun& r) {
            const NodeScore& sc = r.result.node[n][m];
            return deg(part == 0   ? sc.total.rms()
                       : part == 1 ? sc.heading.rms()
                                   : sc.inclination.rms());
          })));
      }
      q.rows.push_back(row);
    }
  out.tables.push_back(q);
  std::vector<double> paper_all, after_all;
  for (const auto& r : out.tables[0].rows)
    for (size_t c = 1; c + 1 < r.size(); c += 3) {
      if (r[c].numeric) paper_all.push_back(r[c].mean);
      if (r[c + 1].numeric) after_all.push_back(r[c + 1].mean);
    }
  out.headline = "mean offset angle over all rates and angles: paper " +
                 fixed(mean_of(paper_all), 2) + " deg, ours after " + fixed(mean_of(after_all), 2) +
                 " deg";
  return out;
}

}  // namespace armtwin::experiments::suite::detail
