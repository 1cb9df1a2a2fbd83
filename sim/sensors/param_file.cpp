#include "sim/sensors/param_file.hpp"

#include "sim/io/toml_reader.hpp"
#include "sim/sensors/kalibr_yaml.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <string_view>

namespace armtwin::sim::sensors {
namespace {

using io::Dimension;
using io::TableReader;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = kStandardGravity;

// The chips' values on sim/io's reader. Absent keys read as nullopt (the base keeps its value);
// `plain` reads bare numbers in the vocabulary's fixed units (Kalibr, MATLAB) instead of
// "<number> <unit>" strings. Errors name the file, the line of the value and the dotted key.
double value_at(const TableReader& r, const toml::node& n, std::string_view key, Dimension d,
                bool plain) {
  if (!plain) return r.quantity_at(n, key, d);
  if (n.is_string()) r.fail_at(n, key, "expected a plain number");
  return r.number_at(n, key);
}

const toml::node* take(TableReader& r, std::string_view key) {
  const toml::node* n = r.table().get(key);
  if (n) r.accept(key);
  return n;
}

std::optional<double> quantity(TableReader& r, std::string_view key, Dimension d,
                               bool plain = false) {
  const toml::node* n = take(r, key);
  if (!n) return std::nullopt;
  return value_at(r, *n, key, d, plain);
}

// Three quantities, or one quantity for all three axes.
std::optional<Eigen::Vector3d> vector3(TableReader& r, std::string_view key, Dimension d,
                                       bool plain = false) {
  const toml::node* n = take(r, key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a) return Eigen::Vector3d::Constant(value_at(r, *n, key, d, plain));
  if (a->size() != 3) r.fail_at(*n, key, "expected 3 values, got " + std::to_string(a->size()));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = value_at(r, *a->get(static_cast<size_t>(i)), key, d, plain);
  return v;
}

// 3x3 as three rows of three quantities.
std::optional<Eigen::Matrix3d> matrix3(TableReader& r, std::string_view key, Dimension d,
                                       bool plain = false) {
  const toml::node* n = take(r, key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) r.fail_at(*n, key, "expected a 3x3 matrix: three rows of three values");
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    const toml::array* row = a->get(static_cast<size_t>(i))->as_array();
    if (!row || row->size() != 3)
      r.fail_at(*n, key, "expected a 3x3 matrix: three rows of three values");
    for (int j = 0; j < 3; ++j)
      m(i, j) = value_at(r, *row->get(static_cast<size_t>(j)), key, d, plain);
  }
  return m;
}

std::optional<int64_t> integer(TableReader& r, std::string_view key, int64_t lo, int64_t hi) {
  if (!r.has(key)) return std::nullopt;
  const int64_t v = r.integer(key);
  if (v < lo || v > hi)
    r.fail(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                    std::to_string(v));
  return v;
}

std::optional<bool> boolean(TableReader& r, std::string_view key) {
  if (!r.has(key)) return std::nullopt;
  return r.boolean(key);
}

// Guards against one quantity set under two vocabularies ("noise_density" and "NoiseDensity").
class Once {
 public:
  explicit Once(TableReader& r) : r_(&r) {}
  // Errors point into the table being read; returns the previous one.
  TableReader* use(TableReader& r) {
    TableReader* prev = r_;
    r_ = &r;
    return prev;
  }
  template <typename T>
  void set(std::string_view slot, std::string_view key, const std::optional<T>& v, T& out) {
    if (!v) return;
    const auto [it, fresh] = by_.emplace(std::string(slot), r_->dotted(key));
    if (!fresh) r_->fail(key, "sets the same quantity as '" + it->second + "'");
    out = *v;
  }
  // Reads `key` of the table in use with `reader` (quantity, vector3 or matrix3; `plain`: bare
  // numbers) and sets `out` from it as set() does.
  template <typename T>
  void read(std::string_view slot, std::string_view key,
            std::optional<T> (*reader)(TableReader&, std::string_view, Dimension, bool),
            Dimension d, T& out, bool plain = false) {
    set(slot, key, reader(*r_, key, d, plain), out);
  }

 private:
  TableReader* r_;
  std::map<std::string, std::string> by_;
};

void require_nonneg(TableReader& r, std::string_view key, double v) {
  if (v < 0.0 || !std::isfinite(v)) r.fail(key, "must be >= 0");
}

void read_enable(TableReader& r, InertialErrorParams::Enable& e, bool* g_sens) {
  auto b = [&](std::string_view k, bool& out) {
    if (auto v = boolean(r, k)) out = *v;
  };
  b("white_noise", e.white_noise);
  b("bias", e.bias);
  b("turn_on_bias", e.turn_on_bias);
  b("bias_instability", e.bias_instability);
  b("random_walk", e.random_walk);
  b("scale_factor", e.scale_factor);
  b("misalignment", e.misalignment);
  b("temperature", e.temperature);
  b("dlpf", e.dlpf);
  b("quantization", e.quantization);
  b("saturation", e.saturation);
  if (g_sens) b("g_sensitivity", *g_sens);
  r.finish();
}

// MATLAB's AxesMisalignment [%]: scalar (every off-diagonal), 3-vector (row i's off-diagonals) or
// 3x3 (off-diagonals; the diagonal is ignored).
Eigen::Matrix3d matlab_misalignment(TableReader& r, std::string_view key) {
  const toml::node* n = r.table().get(key);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  const toml::array* a = n->as_array();
  if (a && a->size() == 3 && a->get(0)->is_array()) {
    m = *matrix3(r, key, Dimension::kDimensionless, true);
  } else {
    const Eigen::Vector3d v = *vector3(r, key, Dimension::kDimensionless, true);
    for (int i = 0; i < 3; ++i) m.row(i).setConstant(v[i]);
  }
  m.diagonal().setZero();
  return m * 1e-2;
}

// One inertial section. is_gyro selects units; fs_sel receives MeasurementRange / Resolution.
void read_inertial(TableReader& r, bool is_gyro, InertialErrorParams& e, Icm20602Params& p,
                   Once& once, std::optional<int>& fs_from_matlab, std::string& fs_key) {
  const Dimension U = is_gyro ? Dimension::kAngularRate : Dimension::kAcceleration;
  const Dimension Ud = is_gyro ? Dimension::kAngularRateDensity : Dimension::kAccelerationDensity;
  const Dimension Urw =
      is_gyro ? Dimension::kAngularRateRandomWalk : Dimension::kAccelerationRandomWalk;
  const Dimension UK =
      is_gyro ? Dimension::kAngularRatePerKelvin : Dimension::kAccelerationPerKelvin;
  const std::string s = is_gyro ? "gyro." : "accel.";
  TableReader* const outer = once.use(r);

  // Our own names.
  once.read(s + "noise_density", "noise_density", quantity, Ud, e.noise_density);
  once.read(s + "bias", "bias", vector3, U, e.bias);
  once.read(s + "turn_on_bias_sigma", "turn_on_bias_sigma", quantity, U, e.turn_on_bias_sigma);
  once.read(s + "bias_instability", "bias_instability", quantity, U, e.bias_instability_sigma);
  once.read(s + "bias_instability_tau", "bias_instability_tau", quantity, Dimension::kTime,
            e.bias_instability_tau_s);
  once.read(s + "random_walk", "random_walk", quantity, Urw, e.random_walk);
  once.read(s + "scale_error", "scale_error", vector3, Dimension::kDimensionless, e.scale_error);
  once.read(s + "scale_error_sigma", "scale_error_sigma", quantity, Dimension::kDimensionless,
            e.scale_error_sigma);
  once.read(s + "misalignment", "misalignment", matrix3, Dimension::kDimensionless, e.misalignment);
  once.read(s + "misalignment_sigma", "misalignment_sigma", quantity, Dimension::kDimensionless,
            e.misalignment_sigma);
  once.read(s + "bias_tempco", "bias_tempco", vector3, UK, e.bias_tempco);
  once.read(s + "bias_tempco_sigma", "bias_tempco_sigma", quantity, UK, e.bias_tempco_sigma);
  once.read(s + "scale_tempco", "scale_tempco", vector3, Dimension::kFractionPerKelvin,
            e.scale_tempco);
  once.read(s + "scale_tempco_sigma", "scale_tempco_sigma", quantity, Dimension::kFractionPerKelvin,
            e.scale_tempco_sigma);
  if (is_gyro) {
    once.read("gyro.g_sensitivity", "g_sensitivity", matrix3, Dimension::kGSensitivity,
              p.gyro_g_sensitivity);
    once.read("gyro.g_sensitivity_sigma", "g_sensitivity_sigma", quantity, Dimension::kGSensitivity,
              p.gyro_g_sensitivity_sigma);
  }

  // MATLAB imuSensor names, SI units (gyro rad/s, accel m/s^2), percentages where MATLAB uses them.
  once.read(s + "noise_density", "NoiseDensity", quantity, Ud, e.noise_density, true);
  once.read(s + "bias_instability", "BiasInstability", quantity, U, e.bias_instability_sigma, true);
  once.read(s + "random_walk", "RandomWalk", quantity, Urw, e.random_walk, true);
  once.read(s + "bias", "ConstantBias", vector3, U, e.bias, true);
  if (r.has("AxesMisalignment")) {
    std::optional<Eigen::Matrix3d> m = matlab_misalignment(r, "AxesMisalignment");
    once.set(s + "misalignment", "AxesMisalignment", m, e.misalignment);
  }
  once.read(s + "bias_tempco", "TemperatureBias", vector3, UK, e.bias_tempco, true);
  if (auto v = vector3(r, "TemperatureScaleFactor", Dimension::kFractionPerKelvin, true)) {
    std::optional<Eigen::Vector3d> frac = *v * 1e-2;  // MATLAB: %/degC
    once.set(s + "scale_tempco", "TemperatureScaleFactor", frac, e.scale_tempco);
  }
  if (is_gyro) {
    if (auto v = vector3(r, "AccelerationBias", Dimension::kGSensitivity, true)) {
      std::optional<Eigen::Matrix3d> g = Eigen::Matrix3d(v->asDiagonal());
      once.set(std::string("gyro.g_sensitivity"), "AccelerationBias", g, p.gyro_g_sensitivity);
    }
  }
  // MeasurementRange [U] picks the smallest full scale that covers it; Resolution [U/LSB] must
  // name one of the chip's four resolutions (within 1 %).
  auto lsb = [&](int fs) { return is_gyro ? gyro_lsb_per_rad_s(fs) : accel_lsb_per_m_s2(fs); };
  if (auto range = quantity(r, "MeasurementRange", U, true)) {
    int fs = -1;
    for (int k = 0; k < 4 && fs < 0; ++k)
      if (32767.0 / lsb(k) >= *range * (1.0 - 1e-3)) fs = k;
    if (fs < 0) r.fail("MeasurementRange", "is beyond the chip's largest full scale");
    fs_from_matlab = fs;
    fs_key = "MeasurementRange";
  }
  if (auto res = quantity(r, "Resolution", Dimension::kDimensionless, true)) {
    int fs = -1;
    for (int k = 0; k < 4; ++k)
      if (std::abs(*res * lsb(k) - 1.0) < 0.01) fs = k;
    if (fs < 0) r.fail("Resolution", "matches none of the chip's four resolutions");
    if (fs_from_matlab && *fs_from_matlab != fs)
      r.fail("Resolution", "selects a different full scale than MeasurementRange");
    fs_from_matlab = fs;
    fs_key = "Resolution";
  }

  if (auto en = r.sub("enable"))
    read_enable(*en, e.enable, is_gyro ? &p.enable_gyro_g_sensitivity : nullptr);
  r.finish();
  once.use(*outer);

  require_nonneg(r, "noise_density", e.noise_density);
  require_nonneg(r, "turn_on_bias_sigma", e.turn_on_bias_sigma);
  require_nonneg(r, "bias_instability", e.bias_instability_sigma);
  require_nonneg(r, "random_walk", e.random_walk);
  require_nonneg(r, "scale_error_sigma", e.scale_error_sigma);
  require_nonneg(r, "misalignment_sigma", e.misalignment_sigma);
  require_nonneg(r, "bias_tempco_sigma", e.bias_tempco_sigma);
  require_nonneg(r, "scale_tempco_sigma", e.scale_tempco_sigma);
  if (!(e.bias_instability_tau_s > 0.0)) r.fail("bias_instability_tau", "must be > 0");
}

int gyro_fs_from_range(TableReader& r, std::string_view key, double range_rad_s) {
  for (int k = 0; k < 4; ++k)
    if (std::abs(range_rad_s / kDeg - 250.0 * (1 << k)) < 1e-6) return k;
  r.fail(key, "must be one of 250, 500, 1000, 2000 dps");
}
int accel_fs_from_range(TableReader& r, std::string_view key, double range_m_s2) {
  for (int k = 0; k < 4; ++k)
    if (std::abs(range_m_s2 / kG - 2.0 * (1 << k)) < 1e-6) return k;
  r.fail(key, "must be one of 2, 4, 8, 16 g");
}

}  // namespace

Icm20602Params load_icm20602_params(const toml::table& table, const std::string& file,
                                    const Icm20602Params& base, const std::string& key_prefix) {
  Icm20602Params p = base;
  TableReader r(table, file, key_prefix);
  Once once(r);

  if (auto v = integer(r, "who_am_i", 0, 255)) p.who_am_i = static_cast<uint8_t>(*v);
  if (auto v = quantity(r, "reset_time", Dimension::kTime)) p.reset_time_s = *v;

  // Kalibr imu.yaml names: rad/s/sqrtHz, rad/s^2/sqrtHz, m/s^2/sqrtHz, m/s^3/sqrtHz, Hz.
  once.read("gyro.noise_density", "gyroscope_noise_density", quantity,
            Dimension::kAngularRateDensity, p.gyro.noise_density, true);
  once.read("gyro.random_walk", "gyroscope_random_walk", quantity,
            Dimension::kAngularRateRandomWalk, p.gyro.random_walk, true);
  once.read("accel.noise_density", "accelerometer_noise_density", quantity,
            Dimension::kAccelerationDensity, p.accel.noise_density, true);
  once.read("accel.random_walk", "accelerometer_random_walk", quantity,
            Dimension::kAccelerationRandomWalk, p.accel.random_walk, true);
  std::optional<double> update_rate = quantity(r, "update_rate", Dimension::kFrequency, true);
  if (r.has("rostopic")) (void)r.string("rostopic");  // so a Kalibr file drops in; not used

  std::optional<int> gyro_fs_m, accel_fs_m;
  std::string gyro_fs_key, accel_fs_key;
  if (auto g = r.sub("gyro")) read_inertial(*g, true, p.gyro, p, once, gyro_fs_m, gyro_fs_key);
  if (auto a = r.sub("accel")) read_inertial(*a, false, p.accel, p, once, accel_fs_m, accel_fs_key);

  if (auto t = r.sub("temperature")) {
    if (auto v = quantity(*t, "start", Dimension::kTemperature)) p.temperature.start_C = *v;
    if (auto v = quantity(*t, "ramp", Dimension::kTemperatureRate)) p.temperature.ramp_K_per_s = *v;
    if (auto v = quantity(*t, "warmup", Dimension::kTemperatureDifference))
      p.temperature.warmup_K = *v;
    if (auto v = quantity(*t, "warmup_tau", Dimension::kTime)) p.temperature.warmup_tau_s = *v;
    t->finish();
    if (!(p.temperature.warmup_tau_s > 0.0)) t->fail("warmup_tau", "must be > 0");
  }

  bool fs_in_config_g = false, fs_in_config_a = false;
  std::optional<TableReader> c = r.sub("config");
  if (c) {
    auto& k = p.config;
    if (auto v = integer(*c, "dlpf_cfg", 0, 7)) k.dlpf_cfg = static_cast<int>(*v);
    if (auto v = integer(*c, "gyro_fchoice_b", 0, 3)) k.gyro_fchoice_b = static_cast<int>(*v);
    if (auto v = integer(*c, "a_dlpf_cfg", 0, 7)) k.a_dlpf_cfg = static_cast<int>(*v);
    if (auto v = integer(*c, "accel_fchoice_b", 0, 1)) k.accel_fchoice_b = static_cast<int>(*v);
    if (auto v = integer(*c, "smplrt_div", 0, 255)) k.smplrt_div = static_cast<int>(*v);
    if (c->has("gyro_fs_sel") && c->has("gyro_range"))
      c->fail("gyro_range", "also given as gyro_fs_sel");
    if (c->has("accel_fs_sel") && c->has("accel_range"))
      c->fail("accel_range", "also given as accel_fs_sel");
    if (auto v = integer(*c, "gyro_fs_sel", 0, 3))
      k.gyro_fs_sel = static_cast<int>(*v), fs_in_config_g = true;
    if (auto v = integer(*c, "accel_fs_sel", 0, 3))
      k.accel_fs_sel = static_cast<int>(*v), fs_in_config_a = true;
    if (auto v = quantity(*c, "gyro_range", Dimension::kAngularRate))
      k.gyro_fs_sel = gyro_fs_from_range(*c, "gyro_range", *v), fs_in_config_g = true;
    if (auto v = quantity(*c, "accel_range", Dimension::kAcceleration))
      k.accel_fs_sel = accel_fs_from_range(*c, "accel_range", *v), fs_in_config_a = true;
    c->finish();
  }
  if (gyro_fs_m) {
    if (fs_in_config_g && *gyro_fs_m != p.config.gyro_fs_sel)
      r.fail("gyro", "'" + gyro_fs_key + "' selects a different full scale than [config]");
    p.config.gyro_fs_sel = *gyro_fs_m;
  }
  if (accel_fs_m) {
    if (fs_in_config_a && *accel_fs_m != p.config.accel_fs_sel)
      r.fail("accel", "'" + accel_fs_key + "' selects a different full scale than [config]");
    p.config.accel_fs_sel = *accel_fs_m;
  }
  if (update_rate) {
    const std::optional<int> div = smplrt_div_for_update_rate(p.config, *update_rate);
    if (!div) r.fail("update_rate", "must be 1000 Hz / (1 + n), n = 0..255, with DLPF_CFG 1..6");
    if (c && c->has("smplrt_div") && *div != p.config.smplrt_div)
      r.fail("update_rate", "disagrees with config.smplrt_div");
    p.config.smplrt_div = *div;
  }
  r.finish();
  if (!(p.reset_time_s >= 0.0)) r.fail("reset_time", "must be >= 0");
  return p;
}

Ak8975Params load_ak8975_params(const toml::table& table, const std::string& file,
                                const Ak8975Params& base, const std::string& key_prefix) {
  Ak8975Params p = base;
  TableReader r(table, file, key_prefix);
  if (auto v = integer(r, "wia", 0, 255)) p.wia = static_cast<uint8_t>(*v);
  if (auto v = integer(r, "info", 0, 255)) p.info = static_cast<uint8_t>(*v);
  if (auto v = quantity(r, "noise", Dimension::kMagneticField)) p.noise_sigma_uT = *v;
  require_nonneg(r, "noise", p.noise_sigma_uT);
  if (const toml::node* n = take(r, "asa")) {
    if (n->is_string() && n->value<std::string>().value() == "random") {
      p.asa_random = true;
    } else if (const toml::array* a = n->as_array(); a && a->size() == 3) {
      for (size_t i = 0; i < 3; ++i) {
        const toml::node* e = a->get(i);
        if (!e->is_integer() || e->value<int64_t>().value() < 0 ||
            e->value<int64_t>().value() > 255)
          r.fail_at(*n, "asa", "expected three integers 0..255 (or \"random\")");
        p.asa[i] = static_cast<uint8_t>(e->value<int64_t>().value());
      }
      p.asa_random = false;
    } else {
      r.fail_at(*n, "asa", "expected three integers 0..255 (or \"random\")");
    }
  }
  if (auto v = quantity(r, "asa_sigma", Dimension::kDimensionless)) p.asa_sigma = *v;
  if (auto v = vector3(r, "hard_iron", Dimension::kMagneticField)) p.hard_iron_S_uT = *v;
  if (auto v = matrix3(r, "soft_iron", Dimension::kDimensionless)) p.soft_iron_S = *v;
  if (const toml::node* n = take(r, "mounting")) {
    if (n->is_string()) {
      const std::string s = n->value<std::string>().value();
      if (s == "mpu9150")
        p.R_SM = mpu9150_mag_mounting();
      else if (s == "identity")
        p.R_SM = Eigen::Matrix3d::Identity();
      else
        r.fail_at(*n, "mounting", "expected \"mpu9150\", \"identity\" or a 3x3 matrix");
    } else {
      p.R_SM = *matrix3(r, "mounting", Dimension::kDimensionless);
      if (!(p.R_SM.transpose() * p.R_SM).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
          std::abs(std::abs(p.R_SM.determinant()) - 1.0) > 1e-6)
        r.fail_at(*n, "mounting", "must be orthonormal (a rotation or reflection of the axes)");
    }
  }
  if (auto v = quantity(r, "conversion_time", Dimension::kTime)) p.conversion_time_s = *v;
  if (!(p.conversion_time_s > 0.0)) r.fail("conversion_time", "must be > 0");
  if (auto v = vector3(r, "self_test_field", Dimension::kMagneticField))
    p.self_test_field_M_uT = *v;
  if (auto en = r.sub("enable")) {
    auto b = [&](std::string_view k, bool& out) {
      if (auto v = boolean(*en, k)) out = *v;
    };
    b("noise", p.enable.noise);
    b("sensitivity", p.enable.sensitivity);
    b("hard_iron", p.enable.hard_iron);
    b("soft_iron", p.enable.soft_iron);
    b("mounting", p.enable.mounting);
    b("dipoles", p.enable.dipoles);
    b("quantization", p.enable.quantization);
    b("saturation", p.enable.saturation);
    en->finish();
  }
  if (const toml::node* n = take(r, "dipole")) {
    const toml::array* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables()) r.fail_at(*n, "dipole", "expected [[dipole]] tables");
    p.dipoles.clear();
    for (size_t i = 0; i < arr->size(); ++i) {
      TableReader d(*arr->get(i)->as_table(), file, r.dotted("dipole[" + std::to_string(i) + "]"));
      MagneticDipole dip;
      if (auto v = quantity(d, "min_distance", Dimension::kLength)) dip.min_distance_m = *v;
      // Either a fixed dipole (position, moment) or keyframes [[dipole.key]] (t, position, moment).
      const bool fixed = d.has("position") || d.has("moment");
      if (fixed) {
        MagneticDipole::Keyframe k;
        if (auto v = vector3(d, "position", Dimension::kLength)) k.p_W = *v;
        if (auto v = vector3(d, "moment", Dimension::kMagneticMoment)) k.moment_W = *v;
        dip.keys.push_back(k);
      }
      if (const toml::node* kn = take(d, "key")) {
        if (fixed) d.fail("key", "give either position/moment or [[...key]] keyframes, not both");
        const toml::array* ka = kn->as_array();
        if (!ka || !ka->is_array_of_tables()) d.fail("key", "expected [[...key]] tables");
        for (size_t j = 0; j < ka->size(); ++j) {
          TableReader kr(*ka->get(j)->as_table(), file, d.dotted("key[" + std::to_string(j) + "]"));
          MagneticDipole::Keyframe k;
          const auto t = quantity(kr, "t", Dimension::kTime);
          if (!t) kr.fail("t", "missing");
          k.t_s = *t;
          if (auto v = vector3(kr, "position", Dimension::kLength)) k.p_W = *v;
          if (auto v = vector3(kr, "moment", Dimension::kMagneticMoment)) k.moment_W = *v;
          kr.finish();
          if (!dip.keys.empty() && !(k.t_s > dip.keys.back().t_s))
            kr.fail("t", "keyframe times must increase");
          dip.keys.push_back(k);
        }
      }
      d.finish();
      if (dip.keys.empty()) d.fail("position", "a dipole needs position and moment, or keyframes");
      p.dipoles.push_back(std::move(dip));
    }
  }
  r.finish();
  return p;
}

std::optional<int> smplrt_div_for_update_rate(const Icm20602Config& config, double update_rate_hz) {
  if (gyro_dlpf(config.dlpf_cfg, config.gyro_fchoice_b).period_ns != 1'000'000) return std::nullopt;
  const double div = 1000.0 / update_rate_hz - 1.0;
  if (!(div >= 0.0 && div <= 255.0) || std::abs(div - std::round(div)) > 1e-9) return std::nullopt;
  return static_cast<int>(std::round(div));
}

Icm20602Params load_icm20602_params(const std::string& path) {
  if (is_kalibr_yaml_path(path)) return load_kalibr_imu_yaml(path);
  const toml::table t = io::parse_toml_file(path);
  return load_icm20602_params(t, path);
}

Ak8975Params load_ak8975_params(const std::string& path) {
  const toml::table t = io::parse_toml_file(path);
  return load_ak8975_params(t, path);
}

}  // namespace armtwin::sim::sensors
