// Quantities with units in configuration files: "30 deg", "5 deg/s", "0.25 ms", "-2.58 uT",
// "0.004 dps/sqrtHz". Each is converted once, on load, to the SI unit of its dimension (README,
// "Frames and units"; the magnetic field in uT). One table of units serves every file armtwin
// reads.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace armtwin::sim::io {

enum class Dimension {
  kAngle,
  kAngularRate,
  kTime,
  kLength,
  kMagneticField,
  kFrequency,
  kMass,
  kTorque,
  kInertia,
  kRotaryDamping,
  kStepRate,
  kStepAccel,
  kAcceleration,
  kMagneticMoment,
  kMagneticGradient,
  kDimensionless,
  // The error terms of inertial sensors (datasheets, Kalibr, MATLAB imuSensor).
  kAngularRateDensity,      // noise density, rad/s/sqrtHz
  kAngularRateRandomWalk,   // rad/s^2/sqrtHz
  kAccelerationDensity,     // m/s^2/sqrtHz
  kAccelerationRandomWalk,  // m/s^3/sqrtHz
  kTemperature,             // degC
  kTemperatureDifference,   // K
  kTemperatureRate,         // K/s
  kFractionPerKelvin,       // 1/K
  kAngularRatePerKelvin,    // rad/s/K
  kAccelerationPerKelvin,   // m/s^2/K
  kGSensitivity,            // rad/s/(m/s^2)
};

// The SI unit a dimension converts to, for messages: "rad", "rad/s", "s", "m", "uT", "Hz", ...
std::string_view si_unit(Dimension d);
// The units accepted for a dimension, for messages: "deg, rad".
std::string accepted_units(Dimension d);

// The factor taking one `unit` of `d` to SI, or nullopt when it is not a unit of `d`. Spellings
// are compared after normalise().
std::optional<double> unit_to_si(std::string_view unit, Dimension d);

// A unit's spelling with spaces dropped, sqrt(x) and the root sign written sqrtx, the micro sign
// u, the degree sign deg, the middle dot *, and superscripts ^2 and ^3: "µT" and "uT", "A·m²" and
// "A*m^2", "deg/s/√Hz" and "deg/s/sqrtHz" are one unit.
std::string normalise_unit(std::string_view unit);

// Parses "<number> <unit>" into the SI value. Returns nullopt and fills `why` when the text is not
// a number followed by a unit of `d` (a number alone is accepted only for kDimensionless).
std::optional<double> parse_quantity(std::string_view text, Dimension d, std::string* why);

}  // namespace armtwin::sim::io
