#include "experiments/tuning/fusion_file.hpp"

#include "fusion/mahony_ekf_fields.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace armtwin::experiments::tuning {
namespace {

std::string fmt_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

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
  auto& m = p.mahony;
  auto& k = p.ekf;
  // Every value is finite; `min` is its lowest allowed value (0 for gains, times, tolerances).
  auto checked = [&](const char* key, double v, double min, bool strict) {
    if (!std::isfinite(v)) f.fail(key, "must be a finite number");
    if (strict ? !(v > min) : !(v >= min))
      f.fail(key, std::string("must be ") + (strict ? "above " : "at least ") + fmt_number(min));
    return static_cast<float>(v);
  };
  auto num = [&](const char* key, float& v, double min = 0.0, bool strict = false) {
    if (f.has(key)) v = checked(key, f.number(key), min, strict);
  };
  auto qty = [&](const char* key, Dimension d, float& v, double min = 0.0, bool strict = false) {
    if (f.has(key)) v = checked(key, f.quantity(key, d), min, strict);
  };
  auto flag = [&](const char* key, bool& v) { v = f.boolean(key, v); };
  auto vec = [&](const char* key, fusion::Vec3<float>& v) {
    if (!f.has(key)) return;
    const Eigen::Vector3d d = f.vector3(key, Dimension::kDimensionless);
    if (!d.allFinite()) f.fail(key, "must be finite numbers");
    if ((d.array() <= 0).any()) f.fail(key, "covariances must be positive");
    v = d.cast<float>();
  };
  auto ordered = [&](const char* key_min, const char* key_max, float lo, float hi) {
    if (lo > hi) f.fail(f.has(key_min) ? key_min : key_max,
                        std::string(key_min) + " exceeds " + key_max);
  };

  num("kp", m.kp);
  num("ki", m.ki);
  qty("integral_limit", Dimension::kAngularRate, m.integral_limit_rad_s);
  qty("accel_min", Dimension::kAcceleration, m.accel_min_mps2);
  qty("accel_max", Dimension::kAcceleration, m.accel_max_mps2, 0.0, true);
  ordered("accel_min", "accel_max", m.accel_min_mps2, m.accel_max_mps2);
  qty("mag_min", Dimension::kMagneticField, m.mag_min_uT);
  qty("mag_max", Dimension::kMagneticField, m.mag_max_uT, 0.0, true);
  ordered("mag_min", "mag_max", m.mag_min_uT, m.mag_max_uT);
  qty("mag_max_age", Dimension::kTime, m.mag_max_age_s);
  num("mag_gain_ratio", m.mag_gain_ratio);
  qty("mag_rate_max", Dimension::kAngularRate, m.mag_rate_max_rad_s);

  auto& r = m.rest;
  flag("rest_bias", r.enabled);
  qty("rest_lp_tau", Dimension::kTime, r.lp_tau_s);
  qty("rest_gyro_tol", Dimension::kAngularRate, r.gyro_tol_rad_s);
  qty("rest_accel_tol", Dimension::kAcceleration, r.accel_tol_mps2);
  qty("rest_rate_max", Dimension::kAngularRate, r.rate_max_rad_s);
  qty("rest_time", Dimension::kTime, r.min_s);
  qty("rest_bias_tau", Dimension::kTime, r.bias_tau_s);

  auto& ar = m.accel_rejection;
  flag("accel_rejection", ar.enabled);
  qty("accel_rejection_angle", Dimension::kAngle, ar.angle_tol_rad, 0.0, true);
  qty("accel_recovery_trigger", Dimension::kTime, ar.recovery_trigger_s, 0.0, true);
  num("accel_recovery_ratio", ar.recovery_ratio, 0.0, true);

  auto& md = m.mag_disturbance;
  flag("mag_rejection", md.enabled);
  num("mag_norm_tol", md.norm_tol, 0.0, true);
  qty("mag_dip_tol", Dimension::kAngle, md.dip_tol_rad, 0.0, true);
  num("mag_hysteresis", md.hysteresis, 0.0, true);
  if (md.hysteresis > 1.0f) f.fail("mag_hysteresis", "must be at most 1");
  qty("mag_undisturbed_time", Dimension::kTime, md.undisturbed_min_s);
  qty("mag_ref_tau", Dimension::kTime, md.ref_tau_s);
  qty("mag_new_field_time", Dimension::kTime, md.new_field_s);

  flag("ekf_bias_corrected_gyro", p.ekf_uses_bias_corrected_gyro);
  vec("ekf_q", k.q_rad2_s);
  vec("ekf_r0", k.r0_rad2);
  num("r_accel_gain", k.r_accel_gain);
  num("r_accel_deadzone", k.r_accel_deadzone);
  num("r_tilt_rejected_scale", k.r_tilt_rejected_scale, 0.0, true);
  num("r_heading_rejected_scale", k.r_heading_rejected_scale, 0.0, true);
}

void read_fusion_file(const std::string& path, fusion::MahonyEkfParams<float>& p) {
  const toml::table root = parse_toml_file(path);
  for (const auto& [k, v] : root)
    if (k.str() != "fusion")
      throw ScenarioError(path, static_cast<int>(v.source().begin.line), 0, std::string(k.str()),
                          "unknown key (a fusion file holds one [fusion] table)");
  const auto* t = root["fusion"].as_table();
  if (!t) throw ScenarioError(path, 1, 0, "fusion", "missing [fusion] table");
  TableReader f(*t, path, "fusion");
  read_fusion_gains(f, p);
  f.finish();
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
  std::vector<std::pair<std::string, const void*>> defaults;
  fusion::forEachParam(d, [&](const char* path, const auto& v, fusion::FieldRole) {
    defaults.emplace_back(path, &v);
  });
  size_t i = 0;
  fusion::forEachParam(p, [&](const char* path, const auto& v, fusion::FieldRole) {
    using V = std::decay_t<decltype(v)>;
    const V& def = *static_cast<const V*>(defaults[i++].second);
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
