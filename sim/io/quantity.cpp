#include "sim/io/quantity.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

namespace armtwin::sim::io {
namespace {

struct UnitDef {
  Dimension dim;
  std::string_view name;  // as listed in messages; matched after normalise_unit()
  double to_si;
};

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.80665;  // standard gravity [m/s^2], the "g" of units and of the chips

// The one table of accepted units, every file's and every dimension's.
constexpr auto kUnits = std::to_array<UnitDef>({
    // clang-format off
    {Dimension::kAngle, "deg", kDeg},
    {Dimension::kAngle, "rad", 1.0},
    {Dimension::kAngularRate, "deg/s", kDeg},
    {Dimension::kAngularRate, "rad/s", 1.0},
    {Dimension::kAngularRate, "dps", kDeg},
    {Dimension::kAngularRate, "deg/h", kDeg / 3600.0},
    {Dimension::kTime, "s", 1.0},
    {Dimension::kTime, "ms", 1e-3},
    {Dimension::kTime, "us", 1e-6},
    {Dimension::kTime, "min", 60.0},
    {Dimension::kTime, "h", 3600.0},
    {Dimension::kLength, "m", 1.0},
    {Dimension::kLength, "cm", 1e-2},
    {Dimension::kLength, "mm", 1e-3},
    {Dimension::kMagneticField, "uT", 1.0},
    {Dimension::kMagneticField, "nT", 1e-3},
    {Dimension::kMagneticField, "mT", 1e3},
    {Dimension::kMagneticField, "G", 100.0},  // gauss
    {Dimension::kMagneticField, "mG", 0.1},
    {Dimension::kFrequency, "Hz", 1.0},
    {Dimension::kFrequency, "kHz", 1e3},
    {Dimension::kMass, "kg", 1.0},
    {Dimension::kMass, "g", 1e-3},
    {Dimension::kTorque, "N m", 1.0},
    {Dimension::kTorque, "mN m", 1e-3},
    {Dimension::kInertia, "kg m^2", 1.0},
    {Dimension::kInertia, "g cm^2", 1e-7},
    {Dimension::kRotaryDamping, "N m s/rad", 1.0},
    {Dimension::kStepRate, "steps/s", 1.0},
    {Dimension::kStepAccel, "steps/s^2", 1.0},
    {Dimension::kAcceleration, "m/s^2", 1.0},
    {Dimension::kAcceleration, "g", kG},
    {Dimension::kAcceleration, "mg", 1e-3 * kG},
    {Dimension::kAcceleration, "ug", 1e-6 * kG},
    {Dimension::kMagneticMoment, "A m^2", 1.0},
    {Dimension::kMagneticMoment, "A*m^2", 1.0},
    {Dimension::kMagneticMoment, "mA m^2", 1e-3},
    {Dimension::kMagneticMoment, "mA*m^2", 1e-3},
    {Dimension::kMagneticGradient, "uT/m", 1.0},
    {Dimension::kMagneticGradient, "nT/m", 1e-3},
    {Dimension::kMagneticGradient, "uT/cm", 1e2},
    {Dimension::kDimensionless, "", 1.0},
    {Dimension::kDimensionless, "%", 1e-2},
    {Dimension::kDimensionless, "ppm", 1e-6},
    {Dimension::kAngularRateDensity, "rad/s/sqrtHz", 1.0},
    {Dimension::kAngularRateDensity, "rad/sqrts", 1.0},
    {Dimension::kAngularRateDensity, "deg/s/sqrtHz", kDeg},
    {Dimension::kAngularRateDensity, "dps/sqrtHz", kDeg},
    {Dimension::kAngularRateDensity, "deg/h/sqrtHz", kDeg / 3600.0},
    {Dimension::kAngularRateDensity, "deg/sqrth", kDeg / 60.0},
    {Dimension::kAngularRateRandomWalk, "rad/s^2/sqrtHz", 1.0},
    {Dimension::kAngularRateRandomWalk, "rad/s/sqrts", 1.0},
    {Dimension::kAngularRateRandomWalk, "deg/s^2/sqrtHz", kDeg},
    {Dimension::kAngularRateRandomWalk, "deg/s/sqrts", kDeg},
    {Dimension::kAngularRateRandomWalk, "dps/sqrts", kDeg},
    {Dimension::kAngularRateRandomWalk, "deg/h/sqrth", kDeg / 3600.0 / 60.0},
    {Dimension::kAccelerationDensity, "m/s^2/sqrtHz", 1.0},
    {Dimension::kAccelerationDensity, "g/sqrtHz", kG},
    {Dimension::kAccelerationDensity, "mg/sqrtHz", 1e-3 * kG},
    {Dimension::kAccelerationDensity, "ug/sqrtHz", 1e-6 * kG},
    {Dimension::kAccelerationRandomWalk, "m/s^3/sqrtHz", 1.0},
    {Dimension::kAccelerationRandomWalk, "m/s^2/sqrts", 1.0},
    {Dimension::kAccelerationRandomWalk, "mg/sqrts", 1e-3 * kG},
    {Dimension::kAccelerationRandomWalk, "ug/sqrts", 1e-6 * kG},
    {Dimension::kAccelerationRandomWalk, "mg/s/sqrtHz", 1e-3 * kG},
    {Dimension::kAccelerationRandomWalk, "ug/s/sqrtHz", 1e-6 * kG},
    {Dimension::kTemperature, "degC", 1.0},
    {Dimension::kTemperature, "C", 1.0},
    {Dimension::kTemperatureDifference, "K", 1.0},
    {Dimension::kTemperatureRate, "K/s", 1.0},
    {Dimension::kTemperatureRate, "K/min", 1.0 / 60.0},
    {Dimension::kFractionPerKelvin, "1/K", 1.0},
    {Dimension::kFractionPerKelvin, "%/K", 1e-2},
    {Dimension::kFractionPerKelvin, "ppm/K", 1e-6},
    {Dimension::kAngularRatePerKelvin, "rad/s/K", 1.0},
    {Dimension::kAngularRatePerKelvin, "deg/s/K", kDeg},
    {Dimension::kAngularRatePerKelvin, "dps/K", kDeg},
    {Dimension::kAccelerationPerKelvin, "m/s^2/K", 1.0},
    {Dimension::kAccelerationPerKelvin, "g/K", kG},
    {Dimension::kAccelerationPerKelvin, "mg/K", 1e-3 * kG},
    {Dimension::kAccelerationPerKelvin, "ug/K", 1e-6 * kG},
    {Dimension::kGSensitivity, "rad/s/(m/s^2)", 1.0},
    {Dimension::kGSensitivity, "dps/g", kDeg / kG},
    {Dimension::kGSensitivity, "deg/s/g", kDeg / kG},
    {Dimension::kGSensitivity, "rad/s/g", 1.0 / kG},
    // clang-format on
});

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

void replace_all(std::string& s, std::string_view from, std::string_view to) {
  for (size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size())
    s.replace(p, from.size(), to);
}

}  // namespace

std::string_view si_unit(Dimension d) {
  switch (d) {
    case Dimension::kAngle:
      return "rad";
    case Dimension::kAngularRate:
      return "rad/s";
    case Dimension::kTime:
      return "s";
    case Dimension::kLength:
      return "m";
    case Dimension::kMagneticField:
      return "uT";
    case Dimension::kFrequency:
      return "Hz";
    case Dimension::kMass:
      return "kg";
    case Dimension::kTorque:
      return "N m";
    case Dimension::kInertia:
      return "kg m^2";
    case Dimension::kRotaryDamping:
      return "N m s/rad";
    case Dimension::kStepRate:
      return "steps/s";
    case Dimension::kStepAccel:
      return "steps/s^2";
    case Dimension::kAcceleration:
      return "m/s^2";
    case Dimension::kMagneticMoment:
      return "A m^2";
    case Dimension::kMagneticGradient:
      return "uT/m";
    case Dimension::kDimensionless:
      return "";
    case Dimension::kAngularRateDensity:
      return "rad/s/sqrtHz";
    case Dimension::kAngularRateRandomWalk:
      return "rad/s^2/sqrtHz";
    case Dimension::kAccelerationDensity:
      return "m/s^2/sqrtHz";
    case Dimension::kAccelerationRandomWalk:
      return "m/s^3/sqrtHz";
    case Dimension::kTemperature:
      return "degC";
    case Dimension::kTemperatureDifference:
      return "K";
    case Dimension::kTemperatureRate:
      return "K/s";
    case Dimension::kFractionPerKelvin:
      return "1/K";
    case Dimension::kAngularRatePerKelvin:
      return "rad/s/K";
    case Dimension::kAccelerationPerKelvin:
      return "m/s^2/K";
    case Dimension::kGSensitivity:
      return "rad/s/(m/s^2)";
  }
  return "";
}

std::string accepted_units(Dimension d) {
  std::string out;
  for (const auto& u : kUnits) {
    if (u.dim != d || u.name.empty()) continue;
    if (!out.empty()) out += ", ";
    out += u.name;
  }
  return out.empty() ? "a plain number" : out;
}

std::string normalise_unit(std::string_view unit) {
  std::string s;
  for (char c : unit)
    if (c != ' ' && c != '\t') s += c;
  replace_all(s, "sqrt(Hz)", "sqrtHz");
  replace_all(s, "sqrt(s)", "sqrts");
  replace_all(s, "sqrt(h)", "sqrth");
  replace_all(s, "\xE2\x88\x9A", "sqrt");  // √
  replace_all(s, "\xC2\xB5", "u");         // µ (micro sign)
  replace_all(s, "\xCE\xBC", "u");         // μ (Greek mu)
  replace_all(s, "\xC2\xB0", "deg");       // °
  replace_all(s, "\xC2\xB7", "*");         // ·
  replace_all(s, "\xC2\xB2", "^2");        // ²
  replace_all(s, "\xC2\xB3", "^3");        // ³
  return s;
}

std::optional<double> unit_to_si(std::string_view unit, Dimension d) {
  const std::string n = normalise_unit(unit);
  for (const auto& u : kUnits)
    if (u.dim == d && normalise_unit(u.name) == n) return u.to_si;
  return std::nullopt;
}

std::optional<double> parse_quantity(std::string_view text, Dimension d, std::string* why) {
  const std::string_view s = trim(text);
  double value = 0.0;
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (!s.empty() && *begin == '+') ++begin;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || !std::isfinite(value)) {
    if (why)
      *why = "expected a number followed by a unit (" + accepted_units(d) + "), got \"" +
             std::string(text) + "\"";
    return std::nullopt;
  }
  const std::string_view unit = trim(std::string_view(ptr, static_cast<size_t>(end - ptr)));
  if (const auto to_si = unit_to_si(unit, d)) {
    // Checked after the conversion: "1e307 G" is a finite number but 1e309 uT is not.
    const double si = value * *to_si;
    if (!std::isfinite(si)) {
      if (why)
        *why = "\"" + std::string(text) + "\" is out of range (not a finite number in " +
               (si_unit(d).empty() ? std::string("SI units") : std::string(si_unit(d))) + ")";
      return std::nullopt;
    }
    return si;
  }
  if (why) {
    if (unit.empty()) {
      *why =
          "\"" + std::string(text) + "\" has no unit; write it with one of: " + accepted_units(d);
    } else {
      *why = "unit \"" + std::string(unit) +
             "\" is not a unit of this quantity; expected one of: " + accepted_units(d);
    }
  }
  return std::nullopt;
}

}  // namespace armtwin::sim::io
