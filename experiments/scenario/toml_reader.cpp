#include "experiments/scenario/toml_reader.hpp"

#include <cmath>
#include <sstream>

namespace armtwin::experiments {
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

}  // namespace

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
  const toml::node* n = key.empty() ? table_ : table_->get(key);
  const auto& src = n ? n->source() : table_->source();
  throw ScenarioError(file_, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column),
                      dotted(key), why);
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
  const toml::node& n = require(key);
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  if (n.is_floating_point()) {
    const double v = n.as_floating_point()->get();
    if (!std::isfinite(v))
      fail(key, std::string("must be a finite number, got ") + (std::isnan(v) ? "nan" : "inf"));
    return v;
  }
  fail(key, std::string("expected a number, got ") + type_name(n));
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
  const toml::node& n = require(key);
  if (d == Dimension::kDimensionless && (n.is_integer() || n.is_floating_point()))
    return number(key);
  if (!n.is_string()) {
    fail(key, std::string("expected a quantity with a unit as a string (e.g. \"1.5 ") +
                  std::string(accepted_units(d).substr(0, accepted_units(d).find(','))) +
                  "\"), got " + type_name(n));
  }
  std::string why;
  const auto v = parse_quantity(n.as_string()->get(), d, &why);
  if (!v) fail(key, why);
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
    if (!v) {
      const auto& src = e.source();
      throw ScenarioError(file_, static_cast<int>(src.begin.line),
                          static_cast<int>(src.begin.column), dotted(key), why);
    }
    out[i] = *v;
  }
  return out;
}

void TableReader::finish() const {
  for (const auto& [k, v] : *table_) {
    if (used_->count(std::string(k.str()))) continue;
    const auto& src = v.source();
    throw ScenarioError(file_, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column),
                        dotted(k.str()), "unknown key");
  }
}

toml::table parse_toml_file(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    if (src.begin.line == 0) throw ScenarioError(path, 0, 0, "", std::string(e.description()));
    throw ScenarioError(path, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column),
                        "", std::string(e.description()));
  }
}

}  // namespace armtwin::experiments
