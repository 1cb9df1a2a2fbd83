// The suite's tables in the paper's layout: the paper's values beside ours (mean ± standard
// deviation over the Monte Carlo seeds), as Markdown, CSV, HTML and JSON.
#pragma once

#include "experiments/suite/notes.hpp"
#include "experiments/suite/suite.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace armtwin::experiments::suite {

// A number over seeds (mean, sample standard deviation, count) or a text.
struct Cell {
  bool numeric = false;
  std::string text;
  double mean = 0.0, std = 0.0;
  int n = 0;
  int digits = 2;
  std::vector<double> values;  // one per seed

  static Cell of_text(std::string t);
  static Cell of_value(double v, int digits = 2);  // a single value (the paper's)
  static Cell of_values(const std::vector<double>& v, int digits = 2);
  std::string str() const;  // "1.23 ± 0.04", "1.23", or the text
  nlohmann::json json() const;
};

struct Table {
  std::string id;       // file stem: tables/<id>.csv
  std::string title;    // "Table 1: offset angle ..."
  std::string caption;  // how ours is measured
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
  // The unit of the numeric columns, written into the CSV's column names ("RMS after [deg]")
  // where a name has none in brackets already; column_units overrides it per column index
  // ("" for a count or an index).
  std::string unit;
  std::map<size_t, std::string> column_units;
  // The cells that have a paper value or claim, with the facts the notes' rules read
  // (experiments/suite/notes.hpp).
  std::vector<PaperComparison> comparisons;

  std::string markdown() const;
  std::string csv() const;  // numeric cells as mean and std columns
  std::string html() const;
  nlohmann::json json() const;
};

// A summary plot drawn by experiments/report/plots.py ("lines" job).
struct LinePlot {
  std::string png;  // relative to the output directory
  std::string title, xlabel, ylabel;
  std::vector<double> x;
  std::vector<std::string> xticklabels;
  struct Series {
    std::string label, style;  // matplotlib format, e.g. "o-", "s--"
    std::vector<double> y, yerr;
  };
  std::vector<Series> series;
  nlohmann::json json() const;
};

struct ExperimentTables {
  size_t experiment = 0;
  std::string description;  // how the experiment is run and scored (HTML-safe text)
  std::vector<Table> tables;
  std::vector<LinePlot> plots;
  std::string headline;  // one line: the paper's claim against ours (from the tables)
};

// The paper's table numbers of a goniometer angle (0 roll, 1 pitch, 2 yaw): {before, after}
// correction, i.e. pitch Tables 2 and 5, yaw 3 and 6, roll 4 and 7.
std::array<int, 2> paper_goniometer_tables(int angle);

// Builds an experiment's tables and summary plots from its runs; warnings go into `notes`.
ExperimentTables make_tables(const SuiteDefinition& def, size_t experiment,
                             const std::vector<SuiteRun>& runs, std::vector<std::string>& notes);

// The side-by-side algorithms on recorded trials (every *.csv / *.mat of `dir`): one row per
// trial and a mean row, per algorithm the RMS total, heading and inclination error of its
// estimate against the trial's reference, run and scored as `armtwin log` does [deg]. A name of
// `fusion_sets` runs the Mahony-EKF with that [fusion] file over the defaults.
Table recordings_table(const std::vector<std::string>& algorithms, const std::string& dir,
                       const std::map<std::string, std::string>& fusion_sets = {});

// The side-by-side table: one row per chosen experiment point and algorithm (in the order of
// `algorithms`), the RMS total, heading and inclination errors of the estimate after correction
// (the chosen filter's) per node, mean ± std over the seeds [deg]. `runs`: the comparison runs.
Table algorithm_table(const SuiteDefinition& def, const std::vector<size_t>& chosen,
                      const std::vector<std::string>& algorithms,
                      const std::vector<SuiteRun>& runs);

}  // namespace armtwin::experiments::suite
