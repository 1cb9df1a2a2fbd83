#include "experiments/scenario/quantity.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>

namespace armtwin::experiments {
namespace {

struct UnitDef {
  Dimension dim;
  std::string_view name;
  double to_si;
};

constexpr double kDeg = std::numbers::pi / 180.0;

// The one table of accepted units. "u" stands in for the micro sign, which is accepted too.
constexpr auto kUnits = std::to_array<UnitDef>({
    // clang-format off
    {Dimension::kAngle, "deg", kDeg},
    {Dimension::kAngle, "rad", 1.0},
    {Dimension::kAngularRate, "deg/s", kDeg},
    {Dimension::kAngularRate, "rad/s", 1.0},
    {Dimension::kAngularRate, "dps", kDeg},
    {Dimension::kTime, "s", 1.0},
    {Dimension::kTime, "ms", 1e-3},
    {Dimension::kTime, "us", 1e-6},
    {Dimension::kTime, "min", 60.0},
    {Dimension::kLength, "m", 1.0},
    {Dimension::kLength, "cm", 1e-2},
    {Dimension::kLength, "mm", 1e-3},
    {Dimension::kMagneticField, "uT", 1.0},
    {Dimension::kMagneticField, "\xC2\xB5T", 1.0},  // µT
    {Dimension::kMagneticField, "nT", 1e-3},
    {Dimension::kMagneticField, "mT", 1e3},
    {Dimension::kMagneticField, "G", 100.0},  // gauss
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
    {Dimension::kAcceleration, "g", 9.80665},  // standard gravity
    {Dimension::kMagneticMoment, "A m^2", 1.0},
    {Dimension::kMagneticMoment, "A*m^2", 1.0},
    {Dimension::kMagneticMoment, "A\xC2\xB7m\xC2\xB2", 1.0},  // A·m²
    {Dimension::kMagneticMoment, "mA m^2", 1e-3},
    {Dimension::kMagneticGradient, "uT/m", 1.0},
    {Dimension::kMagneticGradient, "\xC2\xB5T/m", 1.0},  // µT/m
    {Dimension::kMagneticGradient, "nT/m", 1e-3},
    {Dimension::kMagneticGradient, "uT/cm", 1e2},
    {Dimension::kDimensionless, "", 1.0},
    {Dimension::kDimensionless, "%", 1e-2},
    // clang-format on
});

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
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
  for (const auto& u : kUnits) {
    if (u.name != unit || u.dim != d) continue;
    // Checked after the conversion: "1e307 G" is a finite number but 1e309 uT is not.
    const double si = value * u.to_si;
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

}  // namespace armtwin::experiments
