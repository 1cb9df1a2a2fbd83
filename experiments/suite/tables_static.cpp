// The static test (Fig. 5): the error of each angle at rest, against the paper's 0.5 deg bound.
#include "experiments/suite/tables_common.hpp"

#include <algorithm>

namespace armtwin::experiments::suite::detail {

ExperimentTables static_tables(const SuiteDefinition& def, size_t ei,
                               const std::vector<SuiteRun>& runs) {
  const Experiment& e = def.experiments.at(ei);
  ExperimentTables out = tables_of(
      ei,
      "Both nodes at rest. Ours: the error of each Euler angle (estimate - truth) over the "
      "scoring window, after the firmware's calibration; drift is the least-squares slope of "
      "that error. The paper (Fig. 5): after the EKF every angle stays within 0.5 deg.");
  const auto rs = point_runs(runs, ei, 0);
  Table t;
  t.id = e.id;
  t.title = "Fig. 5, static test: error of each angle at rest";
  t.caption = "deg and deg/min; ours = mean ± std over " + std::to_string(rs.size()) +
              " seeds of each run's figure";
  const ErrorSources sources = point_sources(def, ei, 0);
  t.columns = {"node",
               "angle",
               "paper (after)",
               "max |err| before",
               "max |err| after",
               "RMS before",
               "RMS after",
               "drift before [deg/min]",
               "drift after [deg/min]"};
  t.unit = "deg";
  for (int n = 0; n < 2; ++n)
    for (int a = 0; a < 3; ++a) {
      std::vector<Cell> row = {Cell::of_text(node_name(n)), Cell::of_text(kAngleKeys[a]),
                               Cell::of_text("within 0.5")};
      for (int what = 0; what < 3; ++what)
        for (int m = 0; m < 2; ++m) {
          row.push_back(Cell::of_values(collect(rs,
                                                [&](const SuiteRun& r) {
                                                  const NodeScore& s = r.result.node[n][m];
                                                  if (what == 0) return deg(s.rpy[a].max_abs());
                                                  if (what == 1) return deg(s.rpy[a].rms());
                                                  return deg(s.drift[a].slope_per_s()) * 60.0;
                                                }),
                                        what == 2 ? 3 : 2));
        }
      PaperComparison c = comparison(t, std::string(node_name(n)) + " " + kAngleKeys[a], 4, e.kind,
                                     Claim::kBound, row[4], 0.5, sources);
      add_run_facts(c, rs, n, kAfter, a);
      c.quantity = "max |error| after";
      t.comparisons.push_back(c);
      t.rows.push_back(row);
    }
  out.tables.push_back(t);
  // The headline: the largest |error| of any angle before and after.
  double wb = 0.0, wa = 0.0;
  for (double x : column_means(out.tables[0], 3)) wb = std::max(wb, x);
  for (double x : column_means(out.tables[0], 4)) wa = std::max(wa, x);
  out.headline = "paper: after the EKF every angle within 0.5 deg; ours: largest |error| " +
                 fixed(wb, 2) + " deg before, " + fixed(wa, 2) + " deg after";
  return out;
}

}  // namespace armtwin::experiments::suite::detail
