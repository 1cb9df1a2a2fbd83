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

#include <optional>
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
// ParamError with the parser's line. A .yaml / .yml path is read as Kalibr's imu.yaml
// (sim/sensors/kalibr_yaml.hpp).
Icm20602Params load_icm20602_params(const std::string& path);
Ak8975Params load_ak8975_params(const std::string& path);

// SMPLRT_DIV for Kalibr's update_rate [Hz] under `config`: 1000 Hz / (1 + n), n = 0..255, which
// needs the gyro path at 1 kHz (DLPF_CFG 1..6, FCHOICE_B 0). nullopt for a rate the chip cannot
// output.
std::optional<int> smplrt_div_for_update_rate(const Icm20602Config& config, double update_rate_hz);

}  // namespace armtwin::sim::sensors
