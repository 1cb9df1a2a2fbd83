// The one reader of armtwin's configuration files (scenarios, chip parameters, fusion sets, tuning,
// suites, gates, log formats): strict reading of TOML tables, where every key must be consumed,
// values carry units, and every error names the file, the line, the column and the dotted key.
#pragma once

#include "sim/io/config_error.hpp"
#include "sim/io/quantity.hpp"

#include <toml++/toml.h>

#include <Eigen/Core>

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace armtwin::sim::io {

// Where a node of a parsed file starts (1-based; 0 for a node made in code).
int line_of(const toml::node& n);
int column_of(const toml::node& n);

// A path written in `file`: kept as given when it exists from the working directory or is
// absolute, else the first that exists of <file's folder>/p and data_path(p) (the data
// directory: an installed share/armtwin, or the source tree; sim/io/data_dir.hpp), else as given.
std::string resolve_path(const std::string& p, const std::string& file);

// A view of one table of a parsed file. Reading a key marks it used; finish() rejects the rest.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string file, std::string prefix);

  bool has(std::string_view key) const;
  std::optional<TableReader> sub(std::string_view key);  // a sub-table, if present
  // The tables of a key holding one table ([a.b]) or an array of them ([[a.b]]), each named
  // "a.b" or "a.b[i]"; absent: none. Anything else is an error naming [[a.b]].
  std::vector<TableReader> tables(std::string_view key);
  // Marks a key as read whose value a later stage checks (e.g. an array of tables).
  void accept(std::string_view key) { used_->insert(std::string(key)); }
  std::vector<std::string> keys() const;  // in file order is not guaranteed

  std::string string(std::string_view key, std::optional<std::string> fallback = std::nullopt);
  // A string naming a file, resolved against this file (resolve_path).
  std::string path(std::string_view key, std::optional<std::string> fallback = std::nullopt);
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

  // One value node of this table's key (e.g. an element of an array) read as a quantity, as
  // quantity() reads a key, or as a plain finite number; errors point at the node.
  double quantity_at(const toml::node& n, std::string_view key, Dimension d) const;
  double number_at(const toml::node& n, std::string_view key) const;

  // Where a key starts in the file; the table's own position when the key is empty or absent.
  int line(std::string_view key = {}) const;
  int column(std::string_view key = {}) const;

  // Errors pointing at a key of this table (or at the table itself when key is empty).
  [[noreturn]] void fail(std::string_view key, const std::string& why) const;
  // An error at a node inside a key's value (an element of an array), named by the key.
  [[noreturn]] void fail_at(const toml::node& n, std::string_view key,
                            const std::string& why) const;
  // Throws "unknown key" for the first key not in `allowed` (a table whose keys depend on its
  // kind).
  void only(std::initializer_list<std::string_view> allowed) const;
  // Throws "unknown key" for the first key that no accessor read.
  void finish() const;

  const toml::table& table() const { return *table_; }
  const std::string& file() const { return file_; }
  std::string dotted(std::string_view key) const;

 private:
  const toml::node& require(std::string_view key) const;
  [[noreturn]] void unknown_key(const toml::key& k, const toml::node& v) const;
  const toml::table* table_;
  std::string file_;
  std::string prefix_;
  std::shared_ptr<std::set<std::string>> used_;  // shared so copies mark the same keys
};

// Parses a TOML file or text (`path` names it in errors); syntax errors become ConfigError with
// the parser's line and column.
toml::table parse_toml_file(const std::string& path);
toml::table parse_toml_text(std::string_view text, const std::string& path);

}  // namespace armtwin::sim::io
