// Strict reading of TOML tables: every key must be consumed, values carry units, and every error
// names the file, the line and the dotted key.
#pragma once

#include "experiments/scenario/quantity.hpp"
#include "sim/io/config_error.hpp"

#include <toml++/toml.h>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace armtwin::experiments {

// A bad scenario: what() reads "FILE:LINE:COL: key 'a.b': why".
using ScenarioError = sim::io::ConfigError;

// A view of one table of a parsed file. Reading a key marks it used; finish() rejects the rest.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string file, std::string prefix);

  bool has(std::string_view key) const;
  std::optional<TableReader> sub(std::string_view key);  // a sub-table, if present
  // Marks a key as read whose value a later stage checks (e.g. an array of tables).
  void accept(std::string_view key) { used_->insert(std::string(key)); }
  std::vector<std::string> keys() const;                 // in file order is not guaranteed

  std::string string(std::string_view key, std::optional<std::string> fallback = std::nullopt);
  // One of `choices`; anything else is an error that lists them.
  std::string choice(std::string_view key, const std::vector<std::string>& choices,
                     std::optional<std::string> fallback = std::nullopt);
  double number(std::string_view key, std::optional<double> fallback = std::nullopt);
  int64_t integer(std::string_view key, std::optional<int64_t> fallback = std::nullopt);
  bool boolean(std::string_view key, std::optional<bool> fallback = std::nullopt);
  // An array of strings (any length; check it at the call site).
  std::vector<std::string> strings(std::string_view key,
                                   std::optional<std::vector<std::string>> fallback = std::nullopt);
  // "<number> <unit>", returned in SI.
  double quantity(std::string_view key, Dimension d, std::optional<double> fallback = std::nullopt);
  // An array of three quantities, e.g. ["0 deg", "10 deg", "0 deg"].
  Eigen::Vector3d vector3(std::string_view key, Dimension d,
                          std::optional<Eigen::Vector3d> fallback = std::nullopt);

  // Errors pointing at a key of this table (or at the table itself when key is empty).
  [[noreturn]] void fail(std::string_view key, const std::string& why) const;
  // Throws for the first key that no accessor read.
  void finish() const;

  const std::string& file() const { return file_; }
  std::string dotted(std::string_view key) const;

 private:
  const toml::node& require(std::string_view key) const;
  const toml::table* table_;
  std::string file_;
  std::string prefix_;
  std::shared_ptr<std::set<std::string>> used_;  // shared so copies mark the same keys
};

// Parses a TOML file; syntax errors become ScenarioError with the parser's line.
toml::table parse_toml_file(const std::string& path);

}  // namespace armtwin::experiments
