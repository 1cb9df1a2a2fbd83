#include "experiments/tuning/fusion_file.hpp"

#include "fusion/mahony_ekf_fields.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace armtwin::experiments::tuning {
namespace {

std::string fmt_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

using P = fusion::MahonyEkfParams<float>;
using K = FusionKey::Kind;
using D = Dimension;

constexpr FusionKey num(const char* name, double min, bool strict, bool mahony,
                        float* (*field)(P&)) {
  return {name, K::kNumber, D::kDimensionless, min, strict, mahony, field, nullptr, nullptr};
}
constexpr FusionKey qty(const char* name, D d, double min, bool strict, bool mahony,
                        float* (*field)(P&)) {
  return {name, K::kQuantity, d, min, strict, mahony, field, nullptr, nullptr};
}
constexpr FusionKey flag(const char* name, bool mahony, bool* (*field)(P&)) {
  return {name, K::kFlag, D::kDimensionless, 0, false, mahony, nullptr, field, nullptr};
}
constexpr FusionKey vec(const char* name, fusion::Vec3<float>* (*field)(P&)) {
  return {name, K::kVector, D::kDimensionless, 0, true, false, nullptr, nullptr, field};
}

// The order is the reader's: a band's maximum after its minimum, as the checks below expect.
const FusionKey kKeys[] = {
    num("kp", 0, false, true, [](P& p) { return &p.mahony.kp; }),
    num("ki", 0, false, true, [](P& p) { return &p.mahony.ki; }),
    qty("integral_limit", D::kAngularRate, 0, false, true,
        [](P& p) { return &p.mahony.integral_limit_rad_s; }),
    qty("accel_min", D::kAcceleration, 0, false, true,
        [](P& p) { return &p.mahony.accel_min_mps2; }),
    qty("accel_max", D::kAcceleration, 0, true, true,
        [](P& p) { return &p.mahony.accel_max_mps2; }),
    qty("mag_min", D::kMagneticField, 0, false, true, [](P& p) { return &p.mahony.mag_min_uT; }),
    qty("mag_max", D::kMagneticField, 0, true, true, [](P& p) { return &p.mahony.mag_max_uT; }),
    qty("mag_max_age", D::kTime, 0, false, true, [](P& p) { return &p.mahony.mag_max_age_s; }),
    num("mag_gain_ratio", 0, false, true, [](P& p) { return &p.mahony.mag_gain_ratio; }),
    qty("mag_rate_max", D::kAngularRate, 0, false, true,
        [](P& p) { return &p.mahony.mag_rate_max_rad_s; }),
    flag("rest_bias", true, [](P& p) { return &p.mahony.rest.enabled; }),
    qty("rest_lp_tau", D::kTime, 0, false, true, [](P& p) { return &p.mahony.rest.lp_tau_s; }),
    qty("rest_gyro_tol", D::kAngularRate, 0, false, true,
        [](P& p) { return &p.mahony.rest.gyro_tol_rad_s; }),
    qty("rest_accel_tol", D::kAcceleration, 0, false, true,
        [](P& p) { return &p.mahony.rest.accel_tol_mps2; }),
    qty("rest_rate_max", D::kAngularRate, 0, false, true,
        [](P& p) { return &p.mahony.rest.rate_max_rad_s; }),
    qty("rest_time", D::kTime, 0, false, true, [](P& p) { return &p.mahony.rest.min_s; }),
    qty("rest_bias_tau", D::kTime, 0, false, true, [](P& p) { return &p.mahony.rest.bias_tau_s; }),
    flag("accel_rejection", true, [](P& p) { return &p.mahony.accel_rejection.enabled; }),
    qty("accel_rejection_angle", D::kAngle, 0, true, true,
        [](P& p) { return &p.mahony.accel_rejection.angle_tol_rad; }),
    qty("accel_recovery_trigger", D::kTime, 0, true, true,
        [](P& p) { return &p.mahony.accel_rejection.recovery_trigger_s; }),
    num("accel_recovery_ratio", 0, true, true,
        [](P& p) { return &p.mahony.accel_rejection.recovery_ratio; }),
    flag("mag_rejection", true, [](P& p) { return &p.mahony.mag_disturbance.enabled; }),
    num("mag_norm_tol", 0, true, true, [](P& p) { return &p.mahony.mag_disturbance.norm_tol; }),
    qty("mag_dip_tol", D::kAngle, 0, true, true,
        [](P& p) { return &p.mahony.mag_disturbance.dip_tol_rad; }),
    num("mag_hysteresis", 0, true, true, [](P& p) { return &p.mahony.mag_disturbance.hysteresis; }),
    qty("mag_undisturbed_time", D::kTime, 0, false, true,
        [](P& p) { return &p.mahony.mag_disturbance.undisturbed_min_s; }),
    qty("mag_ref_tau", D::kTime, 0, false, true,
        [](P& p) { return &p.mahony.mag_disturbance.ref_tau_s; }),
    qty("mag_new_field_time", D::kTime, 0, false, true,
        [](P& p) { return &p.mahony.mag_disturbance.new_field_s; }),
    // The EKF's gyro input depends on Mahony's state, so it is a Mahony-side switch.
    flag("ekf_bias_corrected_gyro", true, [](P& p) { return &p.ekf_uses_bias_corrected_gyro; }),
    vec("ekf_q", [](P& p) { return &p.ekf.q_rad2_s; }),
    vec("ekf_r0", [](P& p) { return &p.ekf.r0_rad2; }),
    num("r_accel_gain", 0, false, false, [](P& p) { return &p.ekf.r_accel_gain; }),
    num("r_accel_deadzone", 0, false, false, [](P& p) { return &p.ekf.r_accel_deadzone; }),
    num("r_tilt_rejected_scale", 0, true, false,
        [](P& p) { return &p.ekf.r_tilt_rejected_scale; }),
    num("r_heading_rejected_scale", 0, true, false,
        [](P& p) { return &p.ekf.r_heading_rejected_scale; }),
};

std::string fmt_exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// The entry of a key table named `name`, null if none.
template <typename Key, size_t N>
const Key* find_key(const Key (&keys)[N], const std::string& name) {
  for (const Key& k : keys)
    if (name == k.name) return &k;
  return nullptr;
}

// The value of a number or quantity key of either table (SI units): finite, and at least (strict:
// above) the key's min; else an error naming the key.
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
      return line + "\"" + fmt_exact(values[0]) + " " + std::string(si_unit(dimension)) + "\"\n";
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
  return kKeys;
}

const FusionKey* find_fusion_key(const std::string& name) {
  return find_key(kKeys, name);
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
    p = preset == "paper" ? fusion::paperMahonyEkfParams<float>() : fusion::MahonyEkfParams<float>{};
    p.mahony.declination_rad = declination_rad;
    p.mahony.use_magnetometer = use_magnetometer;
  }
  for (const FusionKey& k : kKeys) {
    if (!f.has(k.name)) continue;
    switch (k.kind) {
      case K::kFlag:
        *k.flag(p) = f.boolean(k.name);
        break;
      case K::kVector: {
        const Eigen::Vector3d d = f.vector3(k.name, Dimension::kDimensionless);
        if (!d.cast<float>().allFinite()) f.fail(k.name, "must be finite numbers");
        if ((d.array() <= 0).any()) f.fail(k.name, "covariances must be positive");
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
  if (m.mag_disturbance.hysteresis > 1.0f) f.fail("mag_hysteresis", "must be at most 1");
}

namespace {

using S = FilterSettings;
constexpr FilterKey other_num(const char* name, D d, double min, bool strict, float* (*field)(S&)) {
  return {name, d == D::kDimensionless ? K::kNumber : K::kQuantity, d, min, strict, field, nullptr};
}
constexpr FilterKey other_flag(const char* name, bool* (*field)(S&)) {
  return {name, K::kFlag, D::kDimensionless, 0, false, nullptr, field};
}

const FilterKey kFilterKeys[] = {
    other_num("madgwick_beta", D::kAngularRate, 0, false,
              [](S& s) { return &s.madgwick.beta_rad_s; }),
    other_num("madgwick_zeta", D::kDimensionless, 0, false,
              [](S& s) { return &s.madgwick.zeta_rad_s2; }),
    other_num("vqf_tau_acc", D::kTime, 0, true, [](S& s) { return &s.vqf.tau_acc_s; }),
    other_num("vqf_tau_mag", D::kTime, 0, true, [](S& s) { return &s.vqf.tau_mag_s; }),
    other_flag("vqf_motion_bias_estimation", [](S& s) { return &s.vqf.motion_bias_est; }),
    other_flag("vqf_rest_bias_estimation", [](S& s) { return &s.vqf.rest_bias_est; }),
    other_flag("vqf_mag_disturbance_rejection", [](S& s) { return &s.vqf.mag_dist_rejection; }),
};

}  // namespace

std::span<const FilterKey> filter_keys() {
  return kFilterKeys;
}

const FilterKey* find_filter_key(const std::string& name) {
  return find_key(kFilterKeys, name);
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
  for (const FilterKey& k : kFilterKeys) {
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
  const toml::table root = parse_toml_file(path);
  for (const auto& [k, v] : root)
    if (k.str() != "fusion")
      throw ScenarioError(path, static_cast<int>(v.source().begin.line), 0, std::string(k.str()),
                          "unknown key (a fusion file holds one [fusion] table)");
  const auto* t = root["fusion"].as_table();
  if (!t) throw ScenarioError(path, 1, 0, "fusion", "missing [fusion] table");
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

}  // namespace armtwin::experiments::tuning
