// Parameter files (TOML) for the sensor models. Three vocabularies are accepted side by side:
//  - our own names, each value a string with its unit ("0.004 dps/sqrtHz"), bare numbers only for
//    dimensionless fractions;
//  - Kalibr's imu.yaml names at the top level of the ICM table, bare numbers in Kalibr's units;
//  - MATLAB imuSensor (gyroparams / accelparams) names in [gyro] / [accel], bare numbers in
//    MATLAB's units.
// docs/sensors.md lists every key with its unit. Unknown keys, a quantity given twice under
// different names, wrong units and out-of-range values are errors naming file, line and key.
#pragma once

#include "sim/io/config_error.hpp"
#include "sim/sensors/ak8975.hpp"
#include "sim/sensors/icm20602.hpp"

#include <toml++/toml.h>

#include <stdexcept>
#include <string>

namespace armtwin::sim::sensors {

// what() reads "FILE:LINE:COL: key 'a.b': why": sim/io's ConfigError, read through sim/io's
// TableReader and its table of units like every other configuration file.
using ParamError = io::ConfigError;

// `table` holds the keys of one chip (a whole parameter file, or a scenario's [sensors.icm20602]
// / [sensors.<node>.ak8975] sub-table); `file_for_errors` names it in messages; `key_prefix` is
// prepended to key names in messages (e.g. "sensors.upper_arm.icm20602"). Keys not given keep
// the value in `base`.
Icm20602Params load_icm20602_params(const toml::table& table, const std::string& file_for_errors,
                                    const Icm20602Params& base = Icm20602Params{},
                                    const std::string& key_prefix = "");
Ak8975Params load_ak8975_params(const toml::table& table, const std::string& file_for_errors,
                                const Ak8975Params& base = Ak8975Params{},
                                const std::string& key_prefix = "");

// Whole-file overloads: the file's top-level table is the chip's table. Syntax errors become
// ParamError with the parser's line.
Icm20602Params load_icm20602_params(const std::string& path);
Ak8975Params load_ak8975_params(const std::string& path);

}  // namespace armtwin::sim::sensors
