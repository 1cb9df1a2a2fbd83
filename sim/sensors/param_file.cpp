#include "sim/sensors/param_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

namespace armtwin::sim::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = kStandardGravity;

enum class Dim {
  kRate,
  kRateDensity,
  kRateRandomWalk,
  kAccel,
  kAccelDensity,
  kAccelRandomWalk,
  kTime,
  kTemperature,
  kTempDiff,
  kTempRate,
  kFraction,
  kFractionPerK,
  kRatePerK,
  kAccelPerK,
  kGSensitivity,
  kField,
  kLength,
  kMoment,
  kFrequency
};

struct Unit {
  Dim dim;
  std::string_view name;  // normalised spelling (see normalise())
  double to_si;
};

// Every accepted unit. SI unit of each dimension first.
const std::array kUnits{
    Unit{Dim::kRate, "rad/s", 1.0},
    Unit{Dim::kRate, "deg/s", kDeg},
    Unit{Dim::kRate, "dps", kDeg},
    Unit{Dim::kRate, "deg/h", kDeg / 3600.0},
    Unit{Dim::kRateDensity, "rad/s/sqrtHz", 1.0},
    Unit{Dim::kRateDensity, "rad/sqrts", 1.0},
    Unit{Dim::kRateDensity, "deg/s/sqrtHz", kDeg},
    Unit{Dim::kRateDensity, "dps/sqrtHz", kDeg},
    Unit{Dim::kRateDensity, "deg/h/sqrtHz", kDeg / 3600.0},
    Unit{Dim::kRateDensity, "deg/sqrth", kDeg / 60.0},
    Unit{Dim::kRateRandomWalk, "rad/s^2/sqrtHz", 1.0},
    Unit{Dim::kRateRandomWalk, "rad/s/sqrts", 1.0},
    Unit{Dim::kRateRandomWalk, "deg/s^2/sqrtHz", kDeg},
    Unit{Dim::kRateRandomWalk, "deg/s/sqrts", kDeg},
    Unit{Dim::kRateRandomWalk, "dps/sqrts", kDeg},
    Unit{Dim::kRateRandomWalk, "deg/h/sqrth", kDeg / 3600.0 / 60.0},
    Unit{Dim::kAccel, "m/s^2", 1.0},
    Unit{Dim::kAccel, "g", kG},
    Unit{Dim::kAccel, "mg", 1e-3 * kG},
    Unit{Dim::kAccel, "ug", 1e-6 * kG},
    Unit{Dim::kAccelDensity, "m/s^2/sqrtHz", 1.0},
    Unit{Dim::kAccelDensity, "g/sqrtHz", kG},
    Unit{Dim::kAccelDensity, "mg/sqrtHz", 1e-3 * kG},
    Unit{Dim::kAccelDensity, "ug/sqrtHz", 1e-6 * kG},
    Unit{Dim::kAccelRandomWalk, "m/s^3/sqrtHz", 1.0},
    Unit{Dim::kAccelRandomWalk, "m/s^2/sqrts", 1.0},
    Unit{Dim::kAccelRandomWalk, "mg/sqrts", 1e-3 * kG},
    Unit{Dim::kAccelRandomWalk, "ug/sqrts", 1e-6 * kG},
    Unit{Dim::kAccelRandomWalk, "mg/s/sqrtHz", 1e-3 * kG},
    Unit{Dim::kAccelRandomWalk, "ug/s/sqrtHz", 1e-6 * kG},
    Unit{Dim::kTime, "s", 1.0},
    Unit{Dim::kTime, "ms", 1e-3},
    Unit{Dim::kTime, "us", 1e-6},
    Unit{Dim::kTime, "min", 60.0},
    Unit{Dim::kTime, "h", 3600.0},
    Unit{Dim::kTemperature, "degC", 1.0},
    Unit{Dim::kTemperature, "C", 1.0},
    Unit{Dim::kTempDiff, "K", 1.0},
    Unit{Dim::kTempRate, "K/s", 1.0},
    Unit{Dim::kTempRate, "K/min", 1.0 / 60.0},
    Unit{Dim::kFraction, "", 1.0},
    Unit{Dim::kFraction, "%", 1e-2},
    Unit{Dim::kFraction, "ppm", 1e-6},
    Unit{Dim::kFractionPerK, "1/K", 1.0},
    Unit{Dim::kFractionPerK, "%/K", 1e-2},
    Unit{Dim::kFractionPerK, "ppm/K", 1e-6},
    Unit{Dim::kRatePerK, "rad/s/K", 1.0},
    Unit{Dim::kRatePerK, "deg/s/K", kDeg},
    Unit{Dim::kRatePerK, "dps/K", kDeg},
    Unit{Dim::kAccelPerK, "m/s^2/K", 1.0},
    Unit{Dim::kAccelPerK, "g/K", kG},
    Unit{Dim::kAccelPerK, "mg/K", 1e-3 * kG},
    Unit{Dim::kAccelPerK, "ug/K", 1e-6 * kG},
    Unit{Dim::kGSensitivity, "rad/s/(m/s^2)", 1.0},
    Unit{Dim::kGSensitivity, "dps/g", kDeg / kG},
    Unit{Dim::kGSensitivity, "deg/s/g", kDeg / kG},
    Unit{Dim::kGSensitivity, "rad/s/g", 1.0 / kG},
    Unit{Dim::kField, "uT", 1.0},
    Unit{Dim::kField, "nT", 1e-3},
    Unit{Dim::kField, "mT", 1e3},
    Unit{Dim::kField, "G", 100.0},
    Unit{Dim::kField, "mG", 0.1},
    Unit{Dim::kLength, "m", 1.0},
    Unit{Dim::kLength, "cm", 1e-2},
    Unit{Dim::kLength, "mm", 1e-3},
    Unit{Dim::kMoment, "A*m^2", 1.0},
    Unit{Dim::kMoment, "Am^2", 1.0},
    Unit{Dim::kMoment, "mA*m^2", 1e-3},
    Unit{Dim::kFrequency, "Hz", 1.0},
    Unit{Dim::kFrequency, "kHz", 1e3},
};

void replace_all(std::string& s, std::string_view from, std::string_view to) {
  for (size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size())
    s.replace(p, from.size(), to);
}

// Spaces dropped, sqrt(x) / the root sign written sqrtx, micro sign u, degree sign deg.
std::string normalise(std::string_view unit) {
  std::string s;
  for (char c : unit)
    if (c != ' ' && c != '\t') s += c;
  replace_all(s, "sqrt(Hz)", "sqrtHz");
  replace_all(s, "sqrt(s)", "sqrts");
  replace_all(s, "sqrt(h)", "sqrth");
  replace_all(s, "\xE2\x88\x9A", "sqrt");  // √
  replace_all(s, "\xC2\xB5", "u");         // µ
  replace_all(s, "\xCE\xBC", "u");         // μ
  replace_all(s, "\xC2\xB0", "deg");       // °
  replace_all(s, "\xC2\xB7", "*");         // ·
  replace_all(s, "\xC2\xB2", "^2");        // ²
  replace_all(s, "\xC2\xB3", "^3");        // ³
  return s;
}

std::string accepted(Dim d) {
  std::string out;
  for (const auto& u : kUnits) {
    if (u.dim != d || u.name.empty()) continue;
    if (!out.empty()) out += ", ";
    out += u.name;
  }
  return out;
}

struct Where {
  int line = 0, column = 0;
};
Where where(const toml::source_region& r) {
  return {static_cast<int>(r.begin.line), static_cast<int>(r.begin.column)};
}

// A strict view of one table: reading marks a key used; finish() rejects the rest.
class Reader {
 public:
  Reader(const toml::table& t, std::string file, std::string prefix)
      : t_(&t), file_(std::move(file)), prefix_(std::move(prefix)) {}

  std::string dotted(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }
  [[noreturn]] void fail_at(const toml::node& n, std::string_view key,
                            const std::string& why) const {
    const Where w = where(n.source());
    throw ParamError(file_, w.line, w.column, dotted(key), why);
  }
  [[noreturn]] void fail(std::string_view key, const std::string& why) const {
    if (const toml::node* n = t_->get(key)) fail_at(*n, key, why);
    const Where w = where(t_->source());
    throw ParamError(file_, w.line, w.column, dotted(key), why);
  }

  const toml::node* get(std::string_view key) {
    const toml::node* n = t_->get(key);
    if (n) used_.insert(std::string(key));
    return n;
  }
  bool has(std::string_view key) const { return t_->get(key) != nullptr; }

  std::optional<Reader> sub(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (!n->is_table()) fail(key, "expected a table");
    return Reader(*n->as_table(), file_, dotted(key));
  }

  // A quantity "<number> <unit>"; bare numbers only for fractions (or when bare_si: fixed units).
  double quantity_of(const toml::node& n, std::string_view key, Dim d, bool bare_si) const {
    if (n.is_number()) {
      if (bare_si || d == Dim::kFraction) {
        const double v = n.value<double>().value();
        if (!std::isfinite(v)) fail_at(n, key, "must be a finite number");
        return v;
      }
      fail_at(n, key,
              "a bare number has no unit; write it as a string with one of: " + accepted(d));
    }
    if (bare_si) fail_at(n, key, "expected a plain number");
    if (!n.is_string())
      fail_at(n, key, "expected \"<number> <unit>\" with a unit of: " + accepted(d));
    const std::string text = n.value<std::string>().value();
    const char* b = text.data();
    const char* e = text.data() + text.size();
    while (b < e && (*b == ' ' || *b == '\t')) ++b;
    if (b < e && *b == '+') ++b;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || !std::isfinite(v))
      fail_at(n, key, "expected \"<number> <unit>\", got \"" + text + "\"");
    const std::string unit = normalise(std::string_view(ptr, static_cast<size_t>(e - ptr)));
    for (const auto& u : kUnits) {
      if (u.dim != d || u.name != unit) continue;
      // Checked after the conversion: "1e307 G" is a finite number but 1e309 uT is not.
      if (!std::isfinite(v * u.to_si))
        fail_at(n, key, "\"" + text + "\" is out of range (not a finite number in SI units)");
      return v * u.to_si;
    }
    fail_at(n, key,
            "unit \"" + std::string(ptr, e) + "\" does not fit here; expected one of: " +
                (accepted(d).empty() ? std::string("a plain number") : accepted(d)));
  }

  std::optional<double> quantity(std::string_view key, Dim d, bool bare_si = false) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    return quantity_of(*n, key, d, bare_si);
  }

  // Three quantities, or one quantity for all three axes.
  std::optional<Eigen::Vector3d> vector3(std::string_view key, Dim d, bool bare_si = false) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (!n->is_array()) {
      const double v = quantity_of(*n, key, d, bare_si);
      return Eigen::Vector3d::Constant(v);
    }
    const toml::array& a = *n->as_array();
    if (a.size() != 3) fail_at(*n, key, "expected 3 values, got " + std::to_string(a.size()));
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = quantity_of(*a.get(static_cast<size_t>(i)), key, d, bare_si);
    return v;
  }

  // 3x3 as three rows of three quantities.
  std::optional<Eigen::Matrix3d> matrix3(std::string_view key, Dim d, bool bare_si = false) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) fail_at(*n, key, "expected a 3x3 matrix: three rows of three values");
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) {
      const toml::array* row = a->get(static_cast<size_t>(i))->as_array();
      if (!row || row->size() != 3)
        fail_at(*n, key, "expected a 3x3 matrix: three rows of three values");
      for (int j = 0; j < 3; ++j)
        m(i, j) = quantity_of(*row->get(static_cast<size_t>(j)), key, d, bare_si);
    }
    return m;
  }

  std::optional<int64_t> integer(std::string_view key, int64_t lo, int64_t hi) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (!n->is_integer()) fail_at(*n, key, "expected an integer");
    const int64_t v = n->value<int64_t>().value();
    if (v < lo || v > hi)
      fail_at(*n, key,
              "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                  std::to_string(v));
    return v;
  }

  std::optional<bool> boolean(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail_at(*n, key, "expected true or false");
    return n->value<bool>().value();
  }

  std::optional<std::string> string(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail_at(*n, key, "expected a string");
    return n->value<std::string>().value();
  }

  void finish() const {
    for (auto&& [k, v] : *t_) {
      if (used_.count(std::string(k.str())) == 0) {
        const Where w = where(k.source().begin.line ? k.source() : v.source());
        throw ParamError(file_, w.line, w.column, dotted(k.str()), "unknown key");
      }
    }
  }

  const toml::table& table() const { return *t_; }
  const std::string& file() const { return file_; }

 private:
  const toml::table* t_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> used_;
};

// Guards against one quantity set under two vocabularies ("noise_density" and "NoiseDensity").
class Once {
 public:
  explicit Once(Reader& r) : r_(&r) {}
  Reader* use(Reader& r) {  // errors point into the table being read; returns the previous one
    Reader* prev = r_;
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

 private:
  Reader* r_;
  std::map<std::string, std::string> by_;
};

void require_nonneg(Reader& r, std::string_view key, double v) {
  if (v < 0.0 || !std::isfinite(v)) r.fail(key, "must be >= 0");
}

void read_enable(Reader& r, InertialErrorParams::Enable& e, bool* g_sens) {
  auto b = [&](std::string_view k, bool& out) {
    if (auto v = r.boolean(k)) out = *v;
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
Eigen::Matrix3d matlab_misalignment(Reader& r, std::string_view key) {
  const toml::node* n = r.table().get(key);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  const toml::array* a = n->as_array();
  if (a && a->size() == 3 && a->get(0)->is_array()) {
    m = *r.matrix3(key, Dim::kFraction, true);
  } else {
    const Eigen::Vector3d v = *r.vector3(key, Dim::kFraction, true);
    for (int i = 0; i < 3; ++i) m.row(i).setConstant(v[i]);
  }
  m.diagonal().setZero();
  return m * 1e-2;
}

// One inertial section. is_gyro selects units; fs_sel receives MeasurementRange / Resolution.
void read_inertial(Reader& r, bool is_gyro, InertialErrorParams& e, Icm20602Params& p, Once& once,
                   std::optional<int>& fs_from_matlab, std::string& fs_key) {
  const Dim U = is_gyro ? Dim::kRate : Dim::kAccel;
  const Dim Ud = is_gyro ? Dim::kRateDensity : Dim::kAccelDensity;
  const Dim Urw = is_gyro ? Dim::kRateRandomWalk : Dim::kAccelRandomWalk;
  const Dim UK = is_gyro ? Dim::kRatePerK : Dim::kAccelPerK;
  const std::string s = is_gyro ? "gyro." : "accel.";
  Reader* const outer = once.use(r);

  // Our own names.
  once.set(s + "noise_density", "noise_density", r.quantity("noise_density", Ud), e.noise_density);
  once.set(s + "bias", "bias", r.vector3("bias", U), e.bias);
  once.set(s + "turn_on_bias_sigma", "turn_on_bias_sigma", r.quantity("turn_on_bias_sigma", U),
           e.turn_on_bias_sigma);
  once.set(s + "bias_instability", "bias_instability", r.quantity("bias_instability", U),
           e.bias_instability_sigma);
  once.set(s + "bias_instability_tau", "bias_instability_tau",
           r.quantity("bias_instability_tau", Dim::kTime), e.bias_instability_tau_s);
  once.set(s + "random_walk", "random_walk", r.quantity("random_walk", Urw), e.random_walk);
  once.set(s + "scale_error", "scale_error", r.vector3("scale_error", Dim::kFraction),
           e.scale_error);
  once.set(s + "scale_error_sigma", "scale_error_sigma",
           r.quantity("scale_error_sigma", Dim::kFraction), e.scale_error_sigma);
  once.set(s + "misalignment", "misalignment", r.matrix3("misalignment", Dim::kFraction),
           e.misalignment);
  once.set(s + "misalignment_sigma", "misalignment_sigma",
           r.quantity("misalignment_sigma", Dim::kFraction), e.misalignment_sigma);
  once.set(s + "bias_tempco", "bias_tempco", r.vector3("bias_tempco", UK), e.bias_tempco);
  once.set(s + "bias_tempco_sigma", "bias_tempco_sigma", r.quantity("bias_tempco_sigma", UK),
           e.bias_tempco_sigma);
  once.set(s + "scale_tempco", "scale_tempco", r.vector3("scale_tempco", Dim::kFractionPerK),
           e.scale_tempco);
  once.set(s + "scale_tempco_sigma", "scale_tempco_sigma",
           r.quantity("scale_tempco_sigma", Dim::kFractionPerK), e.scale_tempco_sigma);
  if (is_gyro) {
    once.set(std::string("gyro.g_sensitivity"), "g_sensitivity",
             r.matrix3("g_sensitivity", Dim::kGSensitivity), p.gyro_g_sensitivity);
    once.set(std::string("gyro.g_sensitivity_sigma"), "g_sensitivity_sigma",
             r.quantity("g_sensitivity_sigma", Dim::kGSensitivity), p.gyro_g_sensitivity_sigma);
  }

  // MATLAB imuSensor names, SI units (gyro rad/s, accel m/s^2), percentages where MATLAB uses them.
  once.set(s + "noise_density", "NoiseDensity", r.quantity("NoiseDensity", Ud, true),
           e.noise_density);
  once.set(s + "bias_instability", "BiasInstability", r.quantity("BiasInstability", U, true),
           e.bias_instability_sigma);
  once.set(s + "random_walk", "RandomWalk", r.quantity("RandomWalk", Urw, true), e.random_walk);
  once.set(s + "bias", "ConstantBias", r.vector3("ConstantBias", U, true), e.bias);
  if (r.has("AxesMisalignment")) {
    std::optional<Eigen::Matrix3d> m = matlab_misalignment(r, "AxesMisalignment");
    r.get("AxesMisalignment");
    once.set(s + "misalignment", "AxesMisalignment", m, e.misalignment);
  }
  once.set(s + "bias_tempco", "TemperatureBias", r.vector3("TemperatureBias", UK, true),
           e.bias_tempco);
  if (auto v = r.vector3("TemperatureScaleFactor", Dim::kFractionPerK, true)) {
    std::optional<Eigen::Vector3d> frac = *v * 1e-2;  // MATLAB: %/degC
    once.set(s + "scale_tempco", "TemperatureScaleFactor", frac, e.scale_tempco);
  }
  if (is_gyro) {
    if (auto v = r.vector3("AccelerationBias", Dim::kGSensitivity, true)) {
      std::optional<Eigen::Matrix3d> g = Eigen::Matrix3d(v->asDiagonal());
      once.set(std::string("gyro.g_sensitivity"), "AccelerationBias", g, p.gyro_g_sensitivity);
    }
  }
  // MeasurementRange [U] picks the smallest full scale that covers it; Resolution [U/LSB] must
  // name one of the chip's four resolutions (within 1 %).
  auto lsb = [&](int fs) { return is_gyro ? gyro_lsb_per_rad_s(fs) : accel_lsb_per_m_s2(fs); };
  if (auto range = r.quantity("MeasurementRange", U, true)) {
    int fs = -1;
    for (int k = 0; k < 4 && fs < 0; ++k)
      if (32767.0 / lsb(k) >= *range * (1.0 - 1e-3)) fs = k;
    if (fs < 0) r.fail("MeasurementRange", "is beyond the chip's largest full scale");
    fs_from_matlab = fs;
    fs_key = "MeasurementRange";
  }
  if (auto res = r.quantity("Resolution", Dim::kFraction, true)) {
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

int gyro_fs_from_range(Reader& r, std::string_view key, double range_rad_s) {
  for (int k = 0; k < 4; ++k)
    if (std::abs(range_rad_s / kDeg - 250.0 * (1 << k)) < 1e-6) return k;
  r.fail(key, "must be one of 250, 500, 1000, 2000 dps");
}
int accel_fs_from_range(Reader& r, std::string_view key, double range_m_s2) {
  for (int k = 0; k < 4; ++k)
    if (std::abs(range_m_s2 / kG - 2.0 * (1 << k)) < 1e-6) return k;
  r.fail(key, "must be one of 2, 4, 8, 16 g");
}

toml::table parse_file(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const Where w = where(e.source());
    throw ParamError(path, w.line, w.column, "", std::string(e.description()));
  }
}

}  // namespace

Icm20602Params load_icm20602_params(const toml::table& table, const std::string& file,
                                    const Icm20602Params& base, const std::string& key_prefix) {
  Icm20602Params p = base;
  Reader r(table, file, key_prefix);
  Once once(r);

  if (auto v = r.integer("who_am_i", 0, 255)) p.who_am_i = static_cast<uint8_t>(*v);
  if (auto v = r.quantity("reset_time", Dim::kTime)) p.reset_time_s = *v;

  // Kalibr imu.yaml names: rad/s/sqrtHz, rad/s^2/sqrtHz, m/s^2/sqrtHz, m/s^3/sqrtHz, Hz.
  once.set("gyro.noise_density", "gyroscope_noise_density",
           r.quantity("gyroscope_noise_density", Dim::kRateDensity, true), p.gyro.noise_density);
  once.set("gyro.random_walk", "gyroscope_random_walk",
           r.quantity("gyroscope_random_walk", Dim::kRateRandomWalk, true), p.gyro.random_walk);
  once.set("accel.noise_density", "accelerometer_noise_density",
           r.quantity("accelerometer_noise_density", Dim::kAccelDensity, true),
           p.accel.noise_density);
  once.set("accel.random_walk", "accelerometer_random_walk",
           r.quantity("accelerometer_random_walk", Dim::kAccelRandomWalk, true),
           p.accel.random_walk);
  std::optional<double> update_rate = r.quantity("update_rate", Dim::kFrequency, true);
  r.string("rostopic");  // accepted so a Kalibr file drops in; not used

  std::optional<int> gyro_fs_m, accel_fs_m;
  std::string gyro_fs_key, accel_fs_key;
  if (auto g = r.sub("gyro")) read_inertial(*g, true, p.gyro, p, once, gyro_fs_m, gyro_fs_key);
  if (auto a = r.sub("accel")) read_inertial(*a, false, p.accel, p, once, accel_fs_m, accel_fs_key);

  if (auto t = r.sub("temperature")) {
    if (auto v = t->quantity("start", Dim::kTemperature)) p.temperature.start_C = *v;
    if (auto v = t->quantity("ramp", Dim::kTempRate)) p.temperature.ramp_K_per_s = *v;
    if (auto v = t->quantity("warmup", Dim::kTempDiff)) p.temperature.warmup_K = *v;
    if (auto v = t->quantity("warmup_tau", Dim::kTime)) p.temperature.warmup_tau_s = *v;
    t->finish();
    if (!(p.temperature.warmup_tau_s > 0.0)) t->fail("warmup_tau", "must be > 0");
  }

  bool fs_in_config_g = false, fs_in_config_a = false;
  std::optional<Reader> c = r.sub("config");
  if (c) {
    auto& k = p.config;
    if (auto v = c->integer("dlpf_cfg", 0, 7)) k.dlpf_cfg = static_cast<int>(*v);
    if (auto v = c->integer("gyro_fchoice_b", 0, 3)) k.gyro_fchoice_b = static_cast<int>(*v);
    if (auto v = c->integer("a_dlpf_cfg", 0, 7)) k.a_dlpf_cfg = static_cast<int>(*v);
    if (auto v = c->integer("accel_fchoice_b", 0, 1)) k.accel_fchoice_b = static_cast<int>(*v);
    if (auto v = c->integer("smplrt_div", 0, 255)) k.smplrt_div = static_cast<int>(*v);
    if (c->has("gyro_fs_sel") && c->has("gyro_range"))
      c->fail("gyro_range", "also given as gyro_fs_sel");
    if (c->has("accel_fs_sel") && c->has("accel_range"))
      c->fail("accel_range", "also given as accel_fs_sel");
    if (auto v = c->integer("gyro_fs_sel", 0, 3))
      k.gyro_fs_sel = static_cast<int>(*v), fs_in_config_g = true;
    if (auto v = c->integer("accel_fs_sel", 0, 3))
      k.accel_fs_sel = static_cast<int>(*v), fs_in_config_a = true;
    if (auto v = c->quantity("gyro_range", Dim::kRate))
      k.gyro_fs_sel = gyro_fs_from_range(*c, "gyro_range", *v), fs_in_config_g = true;
    if (auto v = c->quantity("accel_range", Dim::kAccel))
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
    // Kalibr's update_rate becomes SMPLRT_DIV (gyro path at 1 kHz only).
    const double div = 1000.0 / *update_rate - 1.0;
    if (gyro_dlpf(p.config.dlpf_cfg, p.config.gyro_fchoice_b).period_ns != 1'000'000 ||
        !(div >= 0.0 && div <= 255.0) || std::abs(div - std::round(div)) > 1e-9)
      r.fail("update_rate", "must be 1000 Hz / (1 + n), n = 0..255, with DLPF_CFG 1..6");
    if (c && c->has("smplrt_div") && static_cast<int>(std::round(div)) != p.config.smplrt_div)
      r.fail("update_rate", "disagrees with config.smplrt_div");
    p.config.smplrt_div = static_cast<int>(std::round(div));
  }
  r.finish();
  if (!(p.reset_time_s >= 0.0)) r.fail("reset_time", "must be >= 0");
  return p;
}

Ak8975Params load_ak8975_params(const toml::table& table, const std::string& file,
                                const Ak8975Params& base, const std::string& key_prefix) {
  Ak8975Params p = base;
  Reader r(table, file, key_prefix);
  if (auto v = r.integer("wia", 0, 255)) p.wia = static_cast<uint8_t>(*v);
  if (auto v = r.integer("info", 0, 255)) p.info = static_cast<uint8_t>(*v);
  if (auto v = r.quantity("noise", Dim::kField)) p.noise_sigma_uT = *v;
  require_nonneg(r, "noise", p.noise_sigma_uT);
  if (const toml::node* n = r.get("asa")) {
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
  if (auto v = r.quantity("asa_sigma", Dim::kFraction)) p.asa_sigma = *v;
  if (auto v = r.vector3("hard_iron", Dim::kField)) p.hard_iron_S_uT = *v;
  if (auto v = r.matrix3("soft_iron", Dim::kFraction)) p.soft_iron_S = *v;
  if (const toml::node* n = r.get("mounting")) {
    if (n->is_string()) {
      const std::string s = n->value<std::string>().value();
      if (s == "mpu9150")
        p.R_SM = mpu9150_mag_mounting();
      else if (s == "identity")
        p.R_SM = Eigen::Matrix3d::Identity();
      else
        r.fail_at(*n, "mounting", "expected \"mpu9150\", \"identity\" or a 3x3 matrix");
    } else {
      p.R_SM = *r.matrix3("mounting", Dim::kFraction);
      if (!(p.R_SM.transpose() * p.R_SM).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
          std::abs(std::abs(p.R_SM.determinant()) - 1.0) > 1e-6)
        r.fail_at(*n, "mounting", "must be orthonormal (a rotation or reflection of the axes)");
    }
  }
  if (auto v = r.quantity("conversion_time", Dim::kTime)) p.conversion_time_s = *v;
  if (!(p.conversion_time_s > 0.0)) r.fail("conversion_time", "must be > 0");
  if (auto v = r.vector3("self_test_field", Dim::kField)) p.self_test_field_M_uT = *v;
  if (auto en = r.sub("enable")) {
    auto b = [&](std::string_view k, bool& out) {
      if (auto v = en->boolean(k)) out = *v;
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
  if (const toml::node* n = r.get("dipole")) {
    const toml::array* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables()) r.fail_at(*n, "dipole", "expected [[dipole]] tables");
    p.dipoles.clear();
    for (size_t i = 0; i < arr->size(); ++i) {
      Reader d(*arr->get(i)->as_table(), file, r.dotted("dipole[" + std::to_string(i) + "]"));
      MagneticDipole dip;
      if (auto v = d.quantity("min_distance", Dim::kLength)) dip.min_distance_m = *v;
      // Either a fixed dipole (position, moment) or keyframes [[dipole.key]] (t, position, moment).
      const bool fixed = d.has("position") || d.has("moment");
      if (fixed) {
        MagneticDipole::Keyframe k;
        if (auto v = d.vector3("position", Dim::kLength)) k.p_W = *v;
        if (auto v = d.vector3("moment", Dim::kMoment)) k.moment_W = *v;
        dip.keys.push_back(k);
      }
      if (const toml::node* kn = d.get("key")) {
        if (fixed) d.fail("key", "give either position/moment or [[...key]] keyframes, not both");
        const toml::array* ka = kn->as_array();
        if (!ka || !ka->is_array_of_tables()) d.fail("key", "expected [[...key]] tables");
        for (size_t j = 0; j < ka->size(); ++j) {
          Reader kr(*ka->get(j)->as_table(), file, d.dotted("key[" + std::to_string(j) + "]"));
          MagneticDipole::Keyframe k;
          const auto t = kr.quantity("t", Dim::kTime);
          if (!t) kr.fail("t", "missing");
          k.t_s = *t;
          if (auto v = kr.vector3("position", Dim::kLength)) k.p_W = *v;
          if (auto v = kr.vector3("moment", Dim::kMoment)) k.moment_W = *v;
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

Icm20602Params load_icm20602_params(const std::string& path) {
  const toml::table t = parse_file(path);
  return load_icm20602_params(t, path);
}

Ak8975Params load_ak8975_params(const std::string& path) {
  const toml::table t = parse_file(path);
  return load_ak8975_params(t, path);
}

}  // namespace armtwin::sim::sensors
