#include "sim/io/toml_reader.hpp"

#include "sim/io/data_dir.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace armtwin::sim::io {
namespace {

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

[[noreturn]] void throw_at(const std::string& file, const toml::node& n, const std::string& key,
                           const std::string& why) {
  throw ConfigError(file, line_of(n), column_of(n), key, why);
}

}  // namespace

int line_of(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

int column_of(const toml::node& n) {
  return static_cast<int>(n.source().begin.column);
}

std::string resolve_path(const std::string& p, const std::string& file) {
  namespace fs = std::filesystem;
  if (path_exists(p) || fs::path(p).is_absolute()) return p;
  const auto beside = fs::path(file).parent_path() / p;
  if (path_exists(beside.string())) return beside.string();
  const std::string data = data_path(p);
  if (path_exists(data)) return data;
  return p;
}

TableReader::TableReader(const toml::table& table, std::string file, std::string prefix)
    : table_(&table),
      file_(std::move(file)),
      prefix_(std::move(prefix)),
      used_(std::make_shared<std::set<std::string>>()) {}

std::string TableReader::dotted(std::string_view key) const {
  if (prefix_.empty()) return std::string(key);
  if (key.empty()) return prefix_;
  return prefix_ + "." + std::string(key);
}

void TableReader::fail(std::string_view key, const std::string& why) const {
  throw ConfigError(file_, line(key), column(key), dotted(key), why);
}

void TableReader::fail_at(const toml::node& n, std::string_view key, const std::string& why) const {
  throw_at(file_, n, dotted(key), why);
}

int TableReader::line(std::string_view key) const {
  const toml::node* n = key.empty() ? nullptr : table_->get(key);
  return line_of(n ? *n : *table_);
}

int TableReader::column(std::string_view key) const {
  const toml::node* n = key.empty() ? nullptr : table_->get(key);
  return column_of(n ? *n : *table_);
}

bool TableReader::has(std::string_view key) const {
  return table_->contains(key);
}

std::vector<std::string> TableReader::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : *table_) out.emplace_back(k.str());
  return out;
}

const toml::node& TableReader::require(std::string_view key) const {
  const toml::node* n = table_->get(key);
  if (!n) fail("", "missing required key '" + dotted(key) + "'");
  used_->insert(std::string(key));
  return *n;
}

std::optional<TableReader> TableReader::sub(std::string_view key) {
  const toml::node* n = table_->get(key);
  if (!n) return std::nullopt;
  used_->insert(std::string(key));
  if (!n->is_table()) fail(key, std::string("expected a table, got ") + type_name(*n));
  return TableReader(*n->as_table(), file_, dotted(key));
}

std::string TableReader::string(std::string_view key, std::optional<std::string> fallback) {
  if (!has(key) && fallback) return *fallback;
  const toml::node& n = require(key);
  if (!n.is_string()) fail(key, std::string("expected a string, got ") + type_name(n));
  return n.as_string()->get();
}

std::string TableReader::path(std::string_view key, std::optional<std::string> fallback) {
  if (!has(key) && fallback) return *fallback;
  return resolve_path(string(key), file_);
}

std::vector<TableReader> TableReader::tables(std::string_view key) {
  std::vector<TableReader> out;
  const toml::node* n = table_->get(key);
  if (!n) return out;
  used_->insert(std::string(key));
  if (const toml::table* t = n->as_table()) {
    out.emplace_back(*t, file_, dotted(key));
  } else if (const toml::array* a = n->as_array()) {
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const std::string name = dotted(key) + "[" + std::to_string(i) + "]";
      if (!e.is_table()) throw_at(file_, e, name, "expected a table ([[" + dotted(key) + "]])");
      out.emplace_back(*e.as_table(), file_, name);
    }
  } else {
    fail(key, "expected [[" + dotted(key) + "]] tables (or one [" + dotted(key) + "] table)");
  }
  return out;
}

std::string TableReader::choice(std::string_view key, const std::vector<std::string>& choices,
                                std::optional<std::string> fallback) {
  const std::string v = string(key, std::move(fallback));
  for (const auto& c : choices)
    if (c == v) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
  fail(key, "\"" + v + "\" is not one of " + list);
}

std::vector<std::string> TableReader::strings(std::string_view key,
                                              std::optional<std::vector<std::string>> fallback) {
  if (!has(key) && fallback) return *fallback;
  const toml::node& n = require(key);
  const toml::array* arr = n.as_array();
  if (!arr) fail(key, std::string("expected an array of strings, got ") + type_name(n));
  std::vector<std::string> out;
  for (const auto& e : *arr) {
    if (!e.is_string()) fail(key, std::string("expected strings, found ") + type_name(e));
    out.push_back(e.as_string()->get());
  }
  return out;
}

double TableReader::number(std::string_view key, std::optional<double> fallback) {
  if (!has(key) && fallback) return *fallback;
  return number_at(require(key), key);
}

double TableReader::number_at(const toml::node& n, std::string_view key) const {
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  if (n.is_floating_point()) {
    const double v = n.as_floating_point()->get();
    if (!std::isfinite(v))
      fail_at(n, key,
              std::string("must be a finite number, got ") + (std::isnan(v) ? "nan" : "inf"));
    return v;
  }
  fail_at(n, key, std::string("expected a number, got ") + type_name(n));
}

int64_t TableReader::integer(std::string_view key, std::optional<int64_t> fallback) {
  if (!has(key) && fallback) return *fallback;
  const toml::node& n = require(key);
  if (!n.is_integer()) fail(key, std::string("expected an integer, got ") + type_name(n));
  return n.as_integer()->get();
}

bool TableReader::boolean(std::string_view key, std::optional<bool> fallback) {
  if (!has(key) && fallback) return *fallback;
  const toml::node& n = require(key);
  if (!n.is_boolean()) fail(key, std::string("expected true or false, got ") + type_name(n));
  return n.as_boolean()->get();
}

double TableReader::quantity(std::string_view key, Dimension d, std::optional<double> fallback) {
  if (!has(key) && fallback) return *fallback;
  return quantity_at(require(key), key, d);
}

double TableReader::quantity_at(const toml::node& n, std::string_view key, Dimension d) const {
  if (d == Dimension::kDimensionless && (n.is_integer() || n.is_floating_point()))
    return number_at(n, key);
  if (!n.is_string()) {
    fail_at(n, key,
            std::string("expected a quantity with a unit as a string (e.g. \"1.5 ") +
                std::string(accepted_units(d).substr(0, accepted_units(d).find(','))) +
                "\"), got " + type_name(n));
  }
  std::string why;
  const auto v = parse_quantity(n.as_string()->get(), d, &why);
  if (!v) fail_at(n, key, why);
  return *v;
}

Eigen::Vector3d TableReader::vector3(std::string_view key, Dimension d,
                                     std::optional<Eigen::Vector3d> fallback) {
  if (!has(key) && fallback) return *fallback;
  const toml::node& n = require(key);
  const toml::array* arr = n.as_array();
  if (!arr || arr->size() != 3) fail(key, "expected an array of three quantities");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    const toml::node& e = *arr->get(static_cast<size_t>(i));
    std::string why;
    std::optional<double> v;
    if (e.is_string()) {
      v = parse_quantity(e.as_string()->get(), d, &why);
    } else if (d == Dimension::kDimensionless && (e.is_integer() || e.is_floating_point())) {
      v = e.is_integer() ? static_cast<double>(e.as_integer()->get())
                         : e.as_floating_point()->get();
      if (!std::isfinite(*v))
        fail(key, "element " + std::to_string(i) + " must be a finite number");
    } else {
      why = std::string("element ") + std::to_string(i) + " is " + type_name(e) +
            ", expected a quantity string";
    }
    if (!v) throw_at(file_, e, dotted(key), why);
    out[i] = *v;
  }
  return out;
}

void TableReader::only(std::initializer_list<std::string_view> allowed) const {
  for (const auto& [k, v] : *table_) {
    bool ok = false;
    for (const auto a : allowed) ok = ok || a == k.str();
    if (!ok) unknown_key(k, v);
  }
}

void TableReader::finish() const {
  for (const auto& [k, v] : *table_)
    if (!used_->count(std::string(k.str()))) unknown_key(k, v);
}

void TableReader::unknown_key(const toml::key& k, const toml::node& v) const {
  // At the key itself; toml++ leaves a key made in code without a position.
  const auto& src = k.source().begin.line ? k.source() : v.source();
  throw ConfigError(file_, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column),
                    dotted(k.str()), "unknown key");
}

toml::table parse_toml_file(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw ConfigError(path, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column),
                      "", std::string(e.description()));
  }
}

toml::table parse_toml_text(std::string_view text, const std::string& path) {
  try {
    return toml::parse(text, std::string_view(path));
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw ConfigError(path, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column),
                      "", std::string(e.description()));
  }
}

}  // namespace armtwin::sim::io
