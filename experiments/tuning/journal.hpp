// The journal: every evaluation ever made, keyed by the exact point (hex floats), so a rerun
// replays what is known and evaluates only the rest, and shard runs merge.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace armtwin::experiments::tuning {

// Objective of a non-finite result: worse than any real one, and still ordered.
inline constexpr double kBadObjective = 1e9;

struct Evaluation {
  std::vector<double> u;      // point in the unit cube
  double objective = 0.0;     // lower is better
  std::vector<double> extra;  // optional per-point figures kept in the journal and trace
};

// A double as a C99 hex-float literal ("%a"): exact, so it reads back bit for bit.
std::string hex_float(double v);

class Journal {
 public:
  // `definition`: a fingerprint of what the objectives depend on (journal_fingerprint); a file
  // holding another one is refused on load, so a changed definition never reuses old values.
  explicit Journal(std::string path = "", std::string definition = "")
      : path_(std::move(path)), definition_(std::move(definition)) {}
  // A missing file is empty; a torn last line is ignored. Throws std::runtime_error naming the
  // file when it was written for another definition.
  void load();
  void save() const;                 // temp file + rename
  void merge(const Journal& other);  // throws if the same point has different values
  const Evaluation* find(const std::vector<double>& u) const;
  void add(const Evaluation& e);
  size_t size() const { return map_.size(); }
  const std::map<std::string, Evaluation>& entries() const { return map_; }
  static std::string key(const std::vector<double>& u);

 private:
  std::string path_, definition_;
  std::map<std::string, Evaluation> map_;
};

}  // namespace armtwin::experiments::tuning
