// Arm tracking (Fig. 8): attitude and joint-angle errors of free motion (the paper shows it
// qualitatively), and per point the node clocks.
#include "experiments/suite/tables_common.hpp"

namespace armtwin::experiments::suite::detail {

ExperimentTables tracking_tables(const SuiteDefinition& def, size_t ei,
                                 const std::vector<SuiteRun>& runs) {
  const Experiment& e = def.experiments.at(ei);
  ExperimentTables out = tables_of(
      ei,
      "Free, smooth random motion of all five joints. The paper (Fig. 8) shows the live 3D arm "
      "qualitatively, with no numbers. Ours: the total rotation error of each node's q_WS and "
      "its heading / inclination split, and the elbow-flexion error of the master's joint "
      "angles (the paper's Euler-angle differences, and from the relative rotation).");
  const auto rs = point_runs(runs, ei, 0);
  Table t;
  t.id = e.id;
  t.title = "Fig. 8, arm tracking: attitude errors [deg]";
  t.caption = "RMS over the scoring window; mean ± std over seeds";
  t.columns = {"quantity", "paper", "before (Mahony)", "after (Mahony-EKF)"};
  t.unit = "deg";
  for (int n = 0; n < 2; ++n)
    for (int q = 0; q < 3; ++q) {
      const char* qn[3] = {"total", "heading", "inclination"};
      std::vector<Cell> row = {Cell::of_text(std::string(node_name(n)) + " " + qn[q] + " RMS"),
                               Cell::of_text("qualitative")};
      for (int m = 0; m < 2; ++m)
        row.push_back(Cell::of_values(collect(rs, [&](const SuiteRun& r) {
          const NodeScore& s = r.result.node[n][m];
          return deg(q == 0 ? s.total.rms() : q == 1 ? s.heading.rms() : s.inclination.rms());
        })));
      t.rows.push_back(row);
    }
  out.tables.push_back(t);
  Table j;
  j.id = e.id + "_joints";
  j.title = "Fig. 8, arm tracking: joint angles from the master [deg]";
  j.caption = "RMS error against the true joint angle, after correction; mean ± std over seeds";
  j.columns = {"joint", "paper", "the paper's way (Euler-angle differences)",
               "from the relative rotation"};
  j.unit = "deg";
  for (int k = 0; k < 2; ++k) {
    std::vector<Cell> row = {Cell::of_text(k == 0 ? "elbow flexion" : "forearm pronation"),
                             Cell::of_text("qualitative")};
    for (int w = 0; w < 2; ++w)
      row.push_back(Cell::of_values(
          collect(rs, [&](const SuiteRun& r) { return deg(r.result.joint[w][k].rms()); })));
    j.rows.push_back(row);
  }
  out.tables.push_back(j);
  if (e.points.size() > 1) {
    // Every point: the joint angles, the attitude after correction and the node clocks.
    Table p;
    p.id = e.id + "_points";
    p.title = "Per point: joint angles, attitude and node clocks";
    p.caption =
        "RMS errors after correction and the master's residual clock skew (its estimate of "
        "slave time minus the slave's true time, over the window); mean ± std over seeds";
    p.columns = {"point",
                 "elbow flexion RMS [deg] (relative rotation)",
                 "forearm pronation RMS [deg] (relative rotation)",
                 "upper arm total RMS [deg]",
                 "forearm total RMS [deg]",
                 "clock skew RMS [us]",
                 "clock skew max [us]"};
    for (size_t pi = 0; pi < e.points.size(); ++pi) {
      const auto prs = point_runs(runs, ei, pi);
      auto of = [&](auto get, int digits) { return Cell::of_values(collect(prs, get), digits); };
      p.rows.push_back(
          {Cell::of_text(e.points[pi].label),
           of([&](const SuiteRun& r) { return deg(r.result.joint[1][0].rms()); }, 3),
           of([&](const SuiteRun& r) { return deg(r.result.joint[1][1].rms()); }, 3),
           of([&](const SuiteRun& r) { return deg(r.result.node[0][kAfter].total.rms()); }, 3),
           of([&](const SuiteRun& r) { return deg(r.result.node[1][kAfter].total.rms()); }, 3),
           of([&](const SuiteRun& r) { return r.result.clock_skew_us.rms(); }, 0),
           of([&](const SuiteRun& r) { return r.result.clock_skew_us.max_abs(); }, 0)});
    }
    out.tables.push_back(p);
  }
  const auto a = column_means(out.tables[0], 3);
  if (a.size() >= 6)
    out.headline = "paper: qualitative; ours: total attitude error RMS after, upper arm " +
                   fixed(a[0], 2) + " deg, forearm " + fixed(a[3], 2) + " deg";
  return out;
}

}  // namespace armtwin::experiments::suite::detail
