#include "experiments/tuning/params.hpp"

#include "fusion/madgwick_fields.hpp"
#include "fusion/mahony_ekf_fields.hpp"
#include "fusion/vqf_fields.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace armtwin::experiments::tuning {

using firmware::tools::filter_key_toml;
using firmware::tools::FilterKey;
using firmware::tools::find_filter_key;
using firmware::tools::find_fusion_key;
using firmware::tools::fusion_key_toml;
using firmware::tools::FusionKey;
namespace {

int axis_of(const std::string& suffix) {
  if (suffix == "roll") return 0;
  if (suffix == "pitch") return 1;
  if (suffix == "yaw") return 2;
  return -1;
}

// Splits "ekf_q.pitch" into its [fusion] key and axis (-1: all three). A tunable key is a number,
// a quantity (tuned in its SI unit) or, per angle or all three, a vector of fusion_keys().
const FusionKey* split_key(const std::string& key, int& axis) {
  const auto dot = key.find('.');
  axis = -1;
  const FusionKey* k = find_fusion_key(key.substr(0, dot));
  if (!k || k->kind == FusionKey::Kind::kFlag) return nullptr;
  if (dot != std::string::npos) {
    axis = axis_of(key.substr(dot + 1));
    if (axis < 0 || k->kind != FusionKey::Kind::kVector) return nullptr;
  }
  return k;
}

}  // namespace

const FusionKey* tuned_fusion_key(const std::string& key) {
  int axis;
  return split_key(key, axis);
}

bool is_param_key(const std::string& key) {
  return tuned_fusion_key(key) != nullptr;
}

void apply_param(fusion::MahonyEkfParams<float>& p, const std::string& key, double value) {
  int axis;
  const FusionKey* k = split_key(key, axis);
  if (!k) throw std::invalid_argument("unknown fusion parameter " + key);
  const float v = static_cast<float>(value);
  if (k->kind != FusionKey::Kind::kVector) {
    *k->number(p) = v;
  } else if (axis < 0) {
    *k->vector(p) = fusion::Vec3<float>::Constant(v);
  } else {
    (*k->vector(p))[axis] = v;
  }
}

double get_param(const fusion::MahonyEkfParams<float>& p, const std::string& key) {
  int axis;
  const FusionKey* k = split_key(key, axis);
  if (!k) throw std::invalid_argument("unknown fusion parameter " + key);
  fusion::MahonyEkfParams<float> q = p;  // the table's accessors take a mutable set
  if (k->kind != FusionKey::Kind::kVector) return *k->number(q);
  return (*k->vector(q))[std::max(axis, 0)];
}

bool is_filter_param_key(const std::string& key) {
  const FilterKey* k = find_filter_key(key);
  return k && k->kind != FusionKey::Kind::kFlag;
}

void apply_filter_param(fusion::FilterSettings<float>& s, const std::string& key, double value) {
  if (const FilterKey* k = find_filter_key(key); k && k->number) {
    *k->number(s) = static_cast<float>(value);
    return;
  }
  apply_param(s.mahony_ekf, key, value);
}

double get_filter_param(const fusion::FilterSettings<float>& s, const std::string& key) {
  if (const FilterKey* k = find_filter_key(key); k && k->number) {
    fusion::FilterSettings<float> c = s;  // the table's accessors take a mutable set
    return *k->number(c);
  }
  return get_param(s.mahony_ekf, key);
}

bool tunes_only_ekf(const std::vector<ParamSpec>& params) {
  for (const auto& p : params) {
    const FusionKey* k = tuned_fusion_key(p.key);
    if (!k || k->mahony) return false;
  }
  return true;
}

std::string fusion_table_lines(const std::vector<ParamSpec>& params,
                               const fusion::FilterSettings<float>& s) {
  std::string toml;
  std::set<std::string> written;
  for (const auto& p : params) {
    if (const FilterKey* fk = find_filter_key(p.key)) {
      if (!written.insert(p.key).second) continue;
      toml += filter_key_toml(*fk, get_filter_param(s, p.key));
      continue;
    }
    const FusionKey* k = tuned_fusion_key(p.key);
    if (!k || !written.insert(k->name).second) continue;
    fusion::MahonyEkfParams<float> bp = s.mahony_ekf;  // the table's accessors take a mutable set
    double v[3] = {0, 0, 0};
    if (k->kind == FusionKey::Kind::kVector) {
      for (int i = 0; i < 3; ++i) v[i] = (*k->vector(bp))[i];
    } else {
      v[0] = *k->number(bp);
    }
    toml += fusion_key_toml(*k, v);
  }
  return toml;
}

double to_value(const ParamSpec& s, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (s.log) return std::exp(std::log(s.min) + u * (std::log(s.max) - std::log(s.min)));
  return s.min + u * (s.max - s.min);
}

double to_unit(const ParamSpec& s, double value) {
  double u = s.log ? (std::log(value) - std::log(s.min)) / (std::log(s.max) - std::log(s.min))
                   : (value - s.min) / (s.max - s.min);
  return std::clamp(u, 0.0, 1.0);
}

namespace {

template <typename Table>
const char* unit_in(const std::string& key) {
  for (const auto& e : Table::kFields)
    if (e.key && key == e.key) return e.unit;
  return nullptr;
}

}  // namespace

std::string param_unit(const std::string& key) {
  // A vector key's angle ("ekf_q.pitch") has the vector's unit.
  const std::string base = key.substr(0, key.find('.'));
  for (const char* u : {unit_in<fusion::MahonyEkfFields<float>>(base),
                        unit_in<fusion::MadgwickFields<float>>(base),
                        unit_in<fusion::VqfFields<float>>(base)})
    if (u) return u;
  return "";
}

std::string param_column(const std::string& key) {
  const std::string unit = param_unit(key);
  if (unit.empty()) return key;
  std::string s = key + "_";
  for (char c : unit) {
    if (c == '/') s += '_';
    else if (c != '^') s += c;
  }
  return s;
}

}  // namespace armtwin::experiments::tuning
