#include "firmware/tools/fusion_file.hpp"

#include "fusion/madgwick_fields.hpp"
#include "fusion/mahony_ekf_fields.hpp"
#include "fusion/vqf_fields.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace armtwin::firmware::tools {
namespace {

std::string fmt_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

using K = FusionKey::Kind;
using D = Dimension;

D dimension_of(fusion::FieldQuantity q) {
  switch (q) {
    case fusion::FieldQuantity::kNumber:
      return D::kDimensionless;
    case fusion::FieldQuantity::kAngle:
      return D::kAngle;
    case fusion::FieldQuantity::kAngularRate:
      return D::kAngularRate;
    case fusion::FieldQuantity::kTime:
      return D::kTime;
    case fusion::FieldQuantity::kAcceleration:
      return D::kAcceleration;
    case fusion::FieldQuantity::kMagneticField:
      return D::kMagneticField;
  }
  return D::kDimensionless;
}

template <typename Field>
K kind_of(const Field& e) {
  switch (e.kind) {
    case fusion::FieldKind::kFlag:
      return K::kFlag;
    case fusion::FieldKind::kVector:
      return K::kVector;
    case fusion::FieldKind::kNumber:
      break;
  }
  return e.quantity == fusion::FieldQuantity::kNumber ? K::kNumber : K::kQuantity;
}

// The keyed entries of fusion/mahony_ekf_fields.hpp, in its order: the reader's order, a band's
// maximum after its minimum, as the checks below expect.
const std::vector<FusionKey>& mahony_ekf_keys() {
  static const std::vector<FusionKey> k = [] {
    std::vector<FusionKey> out;
    for (const auto& e : fusion::MahonyEkfFields<float>::kFields) {
      if (!e.key) continue;
      out.push_back({e.key, kind_of(e), dimension_of(e.quantity), e.min, e.min_strict, e.max,
                     fusion::setsMahony(e.role), e.number, e.flag, e.vector});
    }
    return out;
  }();
  return k;
}

// A FilterKey's accessors reach a filter's entry of FilterSettings through its table: one
// function per entry, so the keys stay plain function pointers.
using S = FilterSettings;
template <typename Table, auto Member, size_t I>
float* filter_number(S& s) {
  return Table::kFields[I].number(s.*Member);
}
template <typename Table, auto Member, size_t I>
bool* filter_flag(S& s) {
  return Table::kFields[I].flag(s.*Member);
}

template <typename Table, auto Member, size_t... I>
void add_filter_keys(std::vector<FilterKey>& out, fusion::Algorithm algorithm,
                     std::index_sequence<I...>) {
  auto one = [&](auto index) {
    constexpr size_t i = decltype(index)::value;
    constexpr const auto& e = Table::kFields[i];
    if constexpr (e.key != nullptr) {
      static_assert(e.kind != fusion::FieldKind::kVector, "a filter key is a number or a flag");
      if constexpr (e.kind == fusion::FieldKind::kFlag) {
        out.push_back({e.key, K::kFlag, D::kDimensionless, e.min, e.min_strict, e.max, nullptr,
                       &filter_flag<Table, Member, i>, algorithm});
      } else {
        out.push_back({e.key, kind_of(e), dimension_of(e.quantity), e.min, e.min_strict, e.max,
                       &filter_number<Table, Member, i>, nullptr, algorithm});
      }
    }
  };
  (one(std::integral_constant<size_t, I>{}), ...);
}

template <typename Table, auto Member>
void add_filter_keys(std::vector<FilterKey>& out, fusion::Algorithm algorithm) {
  add_filter_keys<Table, Member>(out, algorithm,
                                 std::make_index_sequence<std::size(Table::kFields)>{});
}

// The keyed entries of fusion/madgwick_fields.hpp, then of vqf_fields.hpp.
const std::vector<FilterKey>& other_filter_keys() {
  static const std::vector<FilterKey> k = [] {
    std::vector<FilterKey> out;
    add_filter_keys<fusion::MadgwickFields<float>, &S::madgwick>(out, fusion::Algorithm::kMadgwick);
    add_filter_keys<fusion::VqfFields<float>, &S::vqf>(out, fusion::Algorithm::kVqf);
    return out;
  }();
  return k;
}

std::string fmt_exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// The entry of a key table named `name`, null if none.
template <typename Key>
const Key* find_key(const std::vector<Key>& keys, const std::string& name) {
  for (const Key& k : keys)
    if (name == k.name) return &k;
  return nullptr;
}

// The value of a number or quantity key of either table (SI units): finite, and at least (strict:
// above) the key's min; else an error naming the key. The key's max is checked on the whole set,
// after the bands (read_fusion_gains).
template <typename Key>
float checked_value(TableReader& f, const Key& k) {
  const double v = k.kind == K::kNumber ? f.number(k.name) : f.quantity(k.name, k.dimension);
  // The firmware holds it as a float: 1e300 is finite as a double but not as a float.
  if (!std::isfinite(static_cast<float>(v)))
    f.fail(k.name, "must be a finite number (within a float's range, 3.4e38)");
  if (k.strict ? !(v > k.min) : !(v >= k.min))
    f.fail(k.name, std::string("must be ") + (k.strict ? "above " : "at least ") +
                       fmt_number(k.min));
  return static_cast<float>(v);
}

std::string key_toml(const char* name, K kind, D dimension, const double* values) {
  std::string line = std::string(name) + " = ";
  switch (kind) {
    case K::kNumber:
      return line + fmt_exact(values[0]) + "\n";
    case K::kQuantity:
      return line + "\"" + fmt_exact(values[0]) + " " +
             std::string(sim::io::si_unit(dimension)) + "\"\n";
    case K::kFlag:
      return line + (values[0] != 0 ? "true" : "false") + "\n";
    case K::kVector:
      return line + "[" + fmt_exact(values[0]) + ", " + fmt_exact(values[1]) + ", " +
             fmt_exact(values[2]) + "]\n";
  }
  return line;
}

}  // namespace

std::span<const FusionKey> fusion_keys() {
  return mahony_ekf_keys();
}

const FusionKey* find_fusion_key(const std::string& name) {
  return find_key(mahony_ekf_keys(), name);
}

std::string fusion_key_toml(const FusionKey& key, const double* values) {
  return key_toml(key.name, key.kind, key.dimension, values);
}

std::string filter_key_toml(const FilterKey& key, double value) {
  return key_toml(key.name, key.kind, key.dimension, &value);
}

fusion::Algorithm read_algorithm(TableReader& f, const char* key, fusion::Algorithm fallback) {
  if (!f.has(key)) return fallback;
  std::vector<std::string> names;
  for (fusion::Algorithm a : fusion::kAlgorithms) names.emplace_back(fusion::algorithmName(a));
  fusion::Algorithm a = fallback;
  fusion::parseAlgorithm(f.choice(key, names).c_str(), a);
  return a;
}

void read_fusion_gains(TableReader& f, fusion::MahonyEkfParams<float>& p) {
  // The preset first: every other key adjusts it.
  if (f.has("preset")) {
    const std::string preset = f.choice("preset", {"robust", "paper"});
    // The site's declination and the node's magnetometer are not the preset's to change.
    const float declination_rad = p.mahony.declination_rad;
    const bool use_magnetometer = p.mahony.use_magnetometer;
    p = preset == "paper" ? fusion::paperMahonyEkfParams<float>()
                          : fusion::MahonyEkfParams<float>{};
    p.mahony.declination_rad = declination_rad;
    p.mahony.use_magnetometer = use_magnetometer;
  }
  for (const FusionKey& k : mahony_ekf_keys()) {
    if (!f.has(k.name)) continue;
    switch (k.kind) {
      case K::kFlag:
        *k.flag(p) = f.boolean(k.name);
        break;
      case K::kVector: {
        const Eigen::Vector3d d = f.vector3(k.name, Dimension::kDimensionless);
        if (!d.cast<float>().allFinite()) f.fail(k.name, "must be finite numbers");
        if ((d.array() <= k.min).any()) f.fail(k.name, "covariances must be positive");
        *k.vector(p) = d.cast<float>();
        break;
      }
      case K::kNumber:
      case K::kQuantity:
        *k.number(p) = checked_value(f, k);
        break;
    }
  }
  const auto& m = p.mahony;
  auto ordered = [&](const char* key_min, const char* key_max, float lo, float hi) {
    if (lo > hi)
      f.fail(f.has(key_min) ? key_min : key_max, std::string(key_min) + " exceeds " + key_max);
  };
  ordered("accel_min", "accel_max", m.accel_min_mps2, m.accel_max_mps2);
  ordered("mag_min", "mag_max", m.mag_min_uT, m.mag_max_uT);
  for (const FusionKey& k : mahony_ekf_keys())
    if (k.number && *k.number(p) > k.max) f.fail(k.name, "must be at most " + fmt_number(k.max));
}

std::span<const FilterKey> filter_keys() {
  return other_filter_keys();
}

const FilterKey* find_filter_key(const std::string& name) {
  return find_key(other_filter_keys(), name);
}

void share_site(FilterSettings& s) {
  const auto& m = s.mahony_ekf.mahony;
  s.madgwick.declination_rad = m.declination_rad;
  s.vqf.declination_rad = m.declination_rad;
  s.madgwick.use_magnetometer = m.use_magnetometer;
  s.vqf.use_magnetometer = m.use_magnetometer;
}

void read_filter_settings(TableReader& f, FilterSettings& s) {
  read_fusion_gains(f, s.mahony_ekf);
  s.algorithm = read_algorithm(f, "algorithm", s.algorithm);
  for (const FilterKey& k : other_filter_keys()) {
    if (!f.has(k.name)) continue;
    if (k.kind == K::kFlag) {
      *k.flag(s) = f.boolean(k.name);
    } else {
      *k.number(s) = checked_value(f, k);
    }
  }
  share_site(s);
}

namespace {

// The one [fusion] table of a fusion file, its reader positioned on it.
template <typename Read>
void read_fusion_table(const std::string& path, Read&& read) {
  const toml::table root = sim::io::parse_toml_file(path);
  for (const auto& [k, v] : root)
    if (k.str() != "fusion")
      throw sim::io::ConfigError(path, sim::io::line_of(v), sim::io::column_of(v),
                                 std::string(k.str()),
                                 "unknown key (a fusion file holds one [fusion] table)");
  const auto* t = root["fusion"].as_table();
  if (!t) throw sim::io::ConfigError(path, 1, 0, "fusion", "missing [fusion] table");
  TableReader f(*t, path, "fusion");
  read(f);
  f.finish();
}

}  // namespace

void read_filter_file(const std::string& path, FilterSettings& s) {
  read_fusion_table(path, [&](TableReader& f) { read_filter_settings(f, s); });
}

void read_fusion_file(const std::string& path, fusion::MahonyEkfParams<float>& p) {
  read_fusion_table(path, [&](TableReader& f) { read_fusion_gains(f, p); });
}

namespace {

std::string hex(float v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%af", static_cast<double>(v));
  return buf;
}

}  // namespace

std::string fusion_params_header(const fusion::MahonyEkfParams<float>& p,
                                 const std::string& source) {
  const fusion::MahonyEkfParams<float> d{};
  std::string body;
  auto one = [&](const std::string& field, float v, float def) {
    if (fusion::sameBits(v, def)) return;
    char num[40];
    std::snprintf(num, sizeof num, "%.9g", static_cast<double>(v));
    body += "  p." + field + " = " + hex(v) + ";  // " + num + "\n";
  };
  // Every field of fusion/mahony_ekf_fields.hpp, in its order, where it differs from the default.
  fusion::forEachParamPair(p, d, [&](const char* path, const auto& v, const auto& def,
                                     fusion::FieldRole) {
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, bool>) {
      if (v != def) body += std::string("  p.") + path + " = " + (v ? "true" : "false") + ";\n";
    } else if constexpr (std::is_same_v<V, float>) {
      one(path, v, def);
    } else {
      const char* axes[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) one(std::string(path) + "." + axes[a] + "()", v[a], def[a]);
    }
  });
  std::string from = source.empty() ? "no file: the defaults of fusion::MahonyEkfParams" : source;
  for (char& c : from)
    if (c == '\n' || c == '\r') c = ' ';
  return "// Generated by armtwin_fusion_header from the build's ARMTWIN_FUSION_PARAMS\n"
         "// (" +
         from +
         ").\n"
         "// Do not edit: reconfigure with -DARMTWIN_FUSION_PARAMS=FILE (docs/tuning.md).\n"
         "#pragma once\n\n"
         "#include \"fusion/mahony_ekf.hpp\"\n\n"
         "namespace armtwin::firmware::node {\n\n"
         "// The fusion parameters this firmware build starts from.\n"
         "inline fusion::MahonyEkfParams<float> build_fusion_params() {\n"
         "  fusion::MahonyEkfParams<float> p{};\n" +
         body +
         "  return p;\n"
         "}\n\n"
         "}  // namespace armtwin::firmware::node\n";
}

}  // namespace armtwin::firmware::tools
