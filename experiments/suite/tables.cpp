#include "experiments/suite/tables.hpp"

#include "experiments/suite/tables_common.hpp"
#include "sim/io/text_io.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace armtwin::experiments::suite {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

std::string md_cell(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += '\\';
    o += c;
  }
  return o;
}

}  // namespace

Cell Cell::of_text(std::string t) {
  Cell c;
  c.text = std::move(t);
  return c;
}

Cell Cell::of_value(double v, int digits) {
  return of_values({v}, digits);
}

Cell Cell::of_values(const std::vector<double>& v, int digits) {
  Cell c;
  c.numeric = true;
  c.digits = digits;
  c.values = v;
  const MeanStd m = mean_std(v);
  c.n = m.n;
  c.mean = c.n ? m.mean : NAN;
  c.std = m.std;
  return c;
}

std::string Cell::str() const {
  if (!numeric) return text;
  if (n > 1) return fixed(mean, digits) + " ± " + fixed(std, digits);
  return fixed(mean, digits);
}

nlohmann::json Cell::json() const {
  if (!numeric) return text;
  return {{"mean", mean},
          {"std", std},
          {"n", n},
          {"ci95", n > 1 ? ci95_half_width(std, n) : 0.0},
          {"values", values}};
}

std::string Table::markdown() const {
  std::ostringstream o;
  o << "### " << title << "\n\n";
  if (!caption.empty()) o << caption << "\n\n";
  o << "|";
  for (const auto& c : columns) o << " " << md_cell(c) << " |";
  o << "\n|";
  for (size_t i = 0; i < columns.size(); ++i) o << "---|";
  o << "\n";
  for (const auto& r : rows) {
    o << "|";
    for (const auto& c : r) o << " " << md_cell(c.str()) << " |";
    o << "\n";
  }
  return o.str();
}

std::string Table::csv() const {
  // Numeric columns get a "<name> std" companion when any of their cells spans several seeds.
  std::vector<bool> has_std(columns.size(), false);
  for (const auto& r : rows)
    for (size_t i = 0; i < r.size() && i < columns.size(); ++i)
      if (r[i].numeric && r[i].n > 1) has_std[i] = true;
  const auto unit_suffix = [&](size_t i) -> std::string {
    if (columns[i].find('[') != std::string::npos) return "";
    std::string u = unit;
    if (const auto it = column_units.find(i); it != column_units.end()) u = it->second;
    bool numeric = false;
    for (const auto& r : rows) numeric = numeric || (i < r.size() && r[i].numeric);
    return numeric && !u.empty() ? " [" + u + "]" : "";
  };
  std::ostringstream o;
  for (size_t i = 0; i < columns.size(); ++i) {
    const std::string u = unit_suffix(i);
    o << (i ? "," : "") << csv_field(columns[i] + u);
    if (has_std[i]) o << "," << csv_field(columns[i] + " std" + u);
  }
  o << "\n";
  for (const auto& r : rows) {
    for (size_t i = 0; i < columns.size(); ++i) {
      const Cell& c = i < r.size() ? r[i] : Cell{};
      if (i) o << ",";
      if (c.numeric) {
        char b[64];
        std::snprintf(b, sizeof b, "%.6g", c.mean);
        o << b;
      } else {
        o << csv_field(c.text);
      }
      if (has_std[i]) {
        o << ",";
        if (c.numeric && c.n > 1) {
          char b[64];
          std::snprintf(b, sizeof b, "%.6g", c.std);
          o << b;
        }
      }
    }
    o << "\n";
  }
  return o.str();
}

std::string Table::html() const {
  std::ostringstream o;
  o << "<table id=\"table-" << sim::io::markup_escaped(id) << "\">\n<caption><b>" << sim::io::markup_escaped(title)
    << "</b>";
  if (!caption.empty()) o << "<br><small>" << sim::io::markup_escaped(caption) << "</small>";
  o << "</caption>\n<tr>";
  for (const auto& c : columns) o << "<th>" << sim::io::markup_escaped(c) << "</th>";
  o << "</tr>\n";
  for (const auto& r : rows) {
    o << "<tr>";
    for (const auto& c : r)
      o << (c.numeric ? "<td class=\"num\">" : "<td>") << sim::io::markup_escaped(c.str()) << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

nlohmann::json Table::json() const {
  nlohmann::json j;
  j["id"] = id;
  j["title"] = title;
  j["caption"] = caption;
  j["columns"] = columns;
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json row = nlohmann::json::array();
    for (const auto& c : r) row.push_back(c.json());
    j["rows"].push_back(row);
  }
  return j;
}

nlohmann::json LinePlot::json() const {
  nlohmann::json j = {{"type", "lines"},           {"png", png},       {"title", title},
                      {"xlabel", xlabel},          {"ylabel", ylabel}, {"x", x},
                      {"xticklabels", xticklabels}};
  j["series"] = nlohmann::json::array();
  for (const auto& s : series)
    j["series"].push_back({{"label", s.label}, {"style", s.style}, {"y", s.y}, {"yerr", s.yerr}});
  return j;
}

std::array<int, 2> paper_goniometer_tables(int angle) {
  switch (angle) {
    case 0:
      return {4, 7};
    case 1:
      return {2, 5};
    default:
      return {3, 6};
  }
}

ExperimentTables make_tables(const SuiteDefinition& def, size_t ei,
                             const std::vector<SuiteRun>& runs, std::vector<std::string>& notes) {
  switch (def.experiments.at(ei).kind) {
    case Kind::kStatic:
      return detail::static_tables(def, ei, runs);
    case Kind::kRig:
      return detail::rig_tables(def, ei, runs);
    case Kind::kElbow:
      return detail::elbow_tables(def, ei, runs);
    case Kind::kGoniometer:
      return detail::goniometer_tables(def, ei, runs, notes);
    case Kind::kTracking:
      return detail::tracking_tables(def, ei, runs);
  }
  ExperimentTables out;
  out.experiment = ei;
  return out;
}

}  // namespace armtwin::experiments::suite
