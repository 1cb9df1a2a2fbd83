#include "experiments/suite/tables_common.hpp"

#include <cmath>
#include <utility>

namespace armtwin::experiments::suite::detail {

const char* node_name(int n) {
  return n == 0 ? "upper arm" : "forearm";
}

double wrap180(double d) {
  d = std::fmod(d + 180.0, 360.0);
  if (d < 0) d += 360.0;
  return d - 180.0;
}

ExperimentTables tables_of(size_t ei, std::string description) {
  ExperimentTables out;
  out.experiment = ei;
  out.description = std::move(description);
  return out;
}

std::vector<const SuiteRun*> point_runs(const std::vector<SuiteRun>& runs, size_t e, size_t p) {
  std::vector<const SuiteRun*> out;
  for (const auto& r : runs)
    if (r.experiment == e && r.point == p) out.push_back(&r);
  return out;
}

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

std::vector<double> column_means(const Table& t, size_t c) {
  std::vector<double> v;
  for (const auto& r : t.rows)
    if (c < r.size() && r[c].numeric) v.push_back(r[c].mean);
  return v;
}

LinePlot::Series series_of(const std::string& label, const std::string& style,
                           const std::vector<Cell>& cells) {
  LinePlot::Series s;
  s.label = label;
  s.style = style;
  for (const auto& c : cells) {
    s.y.push_back(c.numeric ? c.mean : NAN);
    s.yerr.push_back(c.numeric ? c.std : 0.0);
  }
  return s;
}

ErrorSources point_sources(const SuiteDefinition& def, size_t ei, size_t p) {
  const Experiment& e = def.experiments.at(ei);
  const std::string& base = e.points.at(p).scenario.empty() ? e.scenario : e.points[p].scenario;
  return error_sources_of(parse_scenario(generate_scenario_text(def, ei, p, 0, false), base));
}

PaperComparison comparison(const Table& t, const std::string& row, size_t col, Kind kind,
                           Claim claim, const Cell& ours, double paper,
                           const ErrorSources& sources) {
  PaperComparison c;
  c.table_id = t.id;
  c.table_title = t.title;
  c.row = row;
  c.column = col < t.columns.size() ? t.columns[col] : "";
  c.kind = kind;
  c.claim = claim;
  c.paper = paper;
  c.ours_mean = ours.mean;
  c.ours_std = ours.std;
  c.ours_n = ours.n;
  c.digits = ours.digits;
  c.sources = sources;
  return c;
}

void add_run_facts(PaperComparison& c, const std::vector<const SuiteRun*>& rs, int n, int m,
                   int angle) {
  c.node = n;
  c.method = m;
  c.angle = angle;
  c.true_pitch_max_deg = mean_of(collect(
      rs, [&](const SuiteRun& r) { return r.result.truth_pitch[n].max_abs() * kRadToDeg; }));
  c.total_rms_deg = mean_of(
      collect(rs, [&](const SuiteRun& r) { return r.result.node[n][m].total.rms() * kRadToDeg; }));
  if (angle >= 0 && !rs.empty() && rs[0]->result.worn) {
    const Cell drawn = Cell::of_values(collect(rs, [&](const SuiteRun& r) {
      return r.result.misalignment_rpy_rad[n][angle] * kRadToDeg;
    }));
    c.misalignment_mean_deg = drawn.mean;
    c.misalignment_std_deg = drawn.std;
  }
}

}  // namespace armtwin::experiments::suite::detail
