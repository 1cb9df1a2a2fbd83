// The journal file: one line per point, "u0,u1,...<TAB>objective<TAB>extra0,extra1,..." in hex
// floats, after comment lines naming it and its definition.
#include "experiments/tuning/journal.hpp"

#include "sim/io/text_io.hpp"

#include <cstdio>
#include <optional>
#include <stdexcept>

namespace armtwin::experiments::tuning {

std::string hex_float(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

std::string Journal::key(const std::vector<double>& u) {
  std::string k;
  for (size_t i = 0; i < u.size(); ++i) {
    if (i) k += ",";
    k += hex_float(u[i]);
  }
  return k;
}

namespace {

// A comma-separated list of numbers; empty items (an empty list) are skipped.
std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  for (const std::string& item : sim::io::split_csv(s)) {
    if (item.empty()) continue;
    size_t used = 0;
    out.push_back(std::stod(item, &used));
    if (used != item.size()) throw std::invalid_argument(item);
  }
  return out;
}

}  // namespace

void Journal::load() {
  const std::optional<std::string> file = sim::io::read_whole_file(path_);
  if (!file) return;
  const std::string& text = *file;
  size_t pos = 0;
  int line = 0;
  static const std::string kDefinition = "# definition ";
  std::string found;
  bool any = false;
  while (true) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // no newline: a torn last line, dropped
    const std::string l = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line;
    if (l.rfind(kDefinition, 0) == 0) found = l.substr(kDefinition.size());
    if (l.empty() || l[0] == '#') continue;
    any = true;
    const auto t1 = l.find('\t');
    const auto t2 = t1 == std::string::npos ? t1 : l.find('\t', t1 + 1);
    try {
      if (t2 == std::string::npos) throw std::invalid_argument("fields");
      Evaluation e;
      e.u = parse_list(l.substr(0, t1));
      e.objective = std::stod(l.substr(t1 + 1, t2 - t1 - 1));
      e.extra = parse_list(l.substr(t2 + 1));
      add(e);
    } catch (const std::exception&) {
      throw std::runtime_error(path_ + ":" + std::to_string(line) + ": bad journal line");
    }
  }
  if (any && !definition_.empty() && found != definition_)
    throw std::runtime_error(
        path_ + ": this journal was written for another definition (definition " +
        (found.empty() ? std::string("unknown") : found) + ", this one " + definition_ +
        "): its parameters, bounds, objective, filter or streams differ, so its values do not "
        "apply. Remove it, or tune into another directory (-o DIR)");
}

void Journal::save() const {
  if (path_.empty()) return;
  std::string text = "# armtwin tune journal: unit-cube point, objective, extras (hex floats)\n";
  if (!definition_.empty()) text += "# definition " + definition_ + "\n";
  for (const auto& [k, e] : map_) {
    text += k + "\t" + hex_float(e.objective) + "\t";
    for (size_t i = 0; i < e.extra.size(); ++i) {
      if (i) text += ",";
      text += hex_float(e.extra[i]);
    }
    text += "\n";
  }
  sim::io::write_file_atomically(path_, text);
}

void Journal::merge(const Journal& other) {
  for (const auto& [k, e] : other.map_) {
    auto it = map_.find(k);
    if (it != map_.end() && (it->second.objective != e.objective || it->second.extra != e.extra))
      throw std::runtime_error("journals disagree at point " + k + " (" + path_ + ", " +
                               other.path_ + "): were they made with the same streams?");
    map_[k] = e;
  }
}

const Evaluation* Journal::find(const std::vector<double>& u) const {
  auto it = map_.find(key(u));
  return it == map_.end() ? nullptr : &it->second;
}

void Journal::add(const Evaluation& e) {
  map_[key(e.u)] = e;
}

}  // namespace armtwin::experiments::tuning
