// The side-by-side tables: the chosen filters on the suite's scenarios and on recorded trials.
#include "experiments/suite/tables.hpp"

#include "experiments/recordings/log_run.hpp"
#include "experiments/suite/tables_common.hpp"
#include "firmware/tools/fusion_file.hpp"

#include <filesystem>

namespace armtwin::experiments::suite {

using detail::collect;
using detail::kRadToDeg;
using detail::node_name;

Table algorithm_table(const SuiteDefinition& def, const std::vector<size_t>& chosen,
                      const std::vector<std::string>& algorithms,
                      const std::vector<SuiteRun>& runs) {
  Table t;
  t.id = "algorithms";
  t.title = "Algorithms side by side: RMS attitude error [deg]";
  t.caption =
      "The same scenarios and seeds run with each filter on both nodes ([fusion] algorithm; "
      "paper = the Mahony-EKF with preset \"paper\"). RMS over the scoring window of the "
      "estimate after correction (the Mahony-EKF's EKF output; any other filter's own "
      "estimate): total rotation error and its heading and inclination parts (BROAD split).";
  t.columns = {"experiment", "point", "algorithm"};
  t.unit = "deg";
  const char* parts[3] = {"total", "heading", "inclination"};
  for (int n = 0; n < 2; ++n)
    for (const char* p : parts) t.columns.push_back(std::string(node_name(n)) + " " + p);
  for (size_t ei : chosen) {
    if (!def.experiments[ei].compare) continue;
    const Experiment& e = def.experiments[ei];
    for (size_t pi = 0; pi < e.points.size(); ++pi)
      for (const std::string& a : algorithms) {
        std::vector<const SuiteRun*> rs;
        for (const auto& r : runs)
          if (r.experiment == ei && r.point == pi && r.algorithm == a) rs.push_back(&r);
        std::vector<Cell> row = {Cell::of_text(e.title), Cell::of_text(e.points[pi].label),
                                 Cell::of_text(a)};
        for (int n = 0; n < 2; ++n) {
          const auto& at = [n](const SuiteRun& r) -> const NodeScore& {
            return r.result.node[n][kAfter];
          };
          row.push_back(Cell::of_values(
              collect(rs, [&](const SuiteRun& r) { return at(r).total.rms() * kRadToDeg; })));
          row.push_back(Cell::of_values(
              collect(rs, [&](const SuiteRun& r) { return at(r).heading.rms() * kRadToDeg; })));
          row.push_back(Cell::of_values(collect(
              rs, [&](const SuiteRun& r) { return at(r).inclination.rms() * kRadToDeg; })));
        }
        t.rows.push_back(std::move(row));
      }
  }
  return t;
}

Table recordings_table(const std::vector<std::string>& algorithms, const std::string& dir,
                       const std::map<std::string, std::string>& fusion_sets) {
  Table t;
  t.id = "recordings";
  t.title = "Algorithms side by side on recordings: RMS attitude error [deg]";
  // The folder's name only: the report reads the same on every machine.
  t.caption = "The same filters on the recorded trials in " +
              std::filesystem::path(dir).lexically_normal().filename().string() +
              "/ (real IMU data, optical reference), run from the first sample and scored with "
              "the BROAD rule as `armtwin log` does: total rotation error and its heading and "
              "inclination parts of each filter's estimate (the Mahony-EKF's after correction).";
  t.columns = {"trial"};
  t.unit = "deg";
  const char* parts[3] = {"total", "heading", "inclination"};
  for (const auto& a : algorithms)
    for (const char* p : parts) t.columns.push_back(a + " " + p);
  std::vector<std::vector<RmsSplit>> per_algorithm(algorithms.size());
  for (const std::string& path : list_trials(dir)) {
    const ImuLog log = read_trial(path);
    std::vector<Cell> row = {Cell::of_text(std::filesystem::path(path).stem().string())};
    for (size_t i = 0; i < algorithms.size(); ++i) {
      LogFilter f;
      if (auto set = fusion_sets.find(algorithms[i]); set != fusion_sets.end()) {
        firmware::tools::read_fusion_file(set->second, f.mahony_ekf);
      } else if (algorithms[i] == "paper") {
        f.mahony_ekf = fusion::paperMahonyEkfParams<fusion::Scalar>();
      } else {
        f.algorithm = parse_algorithm(algorithms[i]);
      }
      const RmsSplit r = score_log_estimate(log, f);
      for (double v : {r.total_deg, r.heading_deg, r.inclination_deg})
        row.push_back(Cell::of_values({v}));
      per_algorithm[i].push_back(r);
    }
    t.rows.push_back(std::move(row));
  }
  std::vector<Cell> mean = {Cell::of_text("mean")};
  for (const auto& splits : per_algorithm) {
    const RmsSplit m = mean_of(splits);
    for (double v : {m.total_deg, m.heading_deg, m.inclination_deg})
      mean.push_back(Cell::of_values({v}));
  }
  t.rows.push_back(std::move(mean));
  return t;
}

}  // namespace armtwin::experiments::suite
