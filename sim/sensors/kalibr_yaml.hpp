// Kalibr's IMU noise file (imu.yaml, ethz-asl/kalibr wiki "IMU Noise Model") read straight into
// the ICM-20602 model's parameters, and written from them, so a Kalibr user's figures drop in and
// armtwin's identified figures go back.
//
// Kalibr and the chip model share one convention: continuous-time densities, discretised with the
// sample period dt as white sigma = N / sqrt(dt) and bias step sigma = K sqrt(dt). So every figure
// is taken over unchanged:
//   gyroscope_noise_density      [rad/s/sqrt(Hz)]   -> gyro.noise_density
//   gyroscope_random_walk        [rad/s^2/sqrt(Hz)] -> gyro.random_walk
//   accelerometer_noise_density  [m/s^2/sqrt(Hz)]   -> accel.noise_density
//   accelerometer_random_walk    [m/s^3/sqrt(Hz)]   -> accel.random_walk
//   update_rate                  [Hz]               -> config.smplrt_div (1000 Hz / (1 + n))
// rostopic, time_offset, T_i_b and model ("calibrated") are accepted and not used: the bus, the
// clocks and the mounting come from the scenario and the URDF. Kalibr's model has no
// Gauss-Markov bias instability, turn-on bias, scale or cross-axis terms: those keep `base`.
//
// Two layouts: the flat imu.yaml Kalibr takes as input, and the one Kalibr writes after a
// calibration (imu-*.yaml, OpenVINS' kalibr_imu_chain.yaml) with the same keys under "imu0:".
// A file with more than one IMU (imu0, imu1, ...) is an error: a sensors file describes one chip.
// The four noise figures are required (Kalibr requires them too); unknown keys, a key given
// twice, a value that is not a plain number (quoted, null, a list), negative or non-finite
// values and YAML syntax errors are ParamError naming the file, line, column and key.
#pragma once

#include "sim/sensors/icm20602.hpp"
#include "sim/sensors/param_file.hpp"

#include <string>

namespace armtwin::sim::sensors {

// True when `path` ends in .yaml or .yml (any case): the sensor-file readers take such a file as
// a Kalibr imu.yaml and every other file as TOML.
bool is_kalibr_yaml_path(const std::string& path);

// Reads the file at `path`.
Icm20602Params load_kalibr_imu_yaml(const std::string& path,
                                    const Icm20602Params& base = Icm20602Params{});
// Reads YAML text; `file_for_errors` names it in messages.
Icm20602Params parse_kalibr_imu_yaml(const std::string& text, const std::string& file_for_errors,
                                     const Icm20602Params& base = Icm20602Params{});

// The four noise figures of `imu` and `update_rate_hz` as a flat Kalibr imu.yaml (rostopic
// "/imu0"), each number in its shortest form that reads back to the same double. `comment` lines
// (without '#') go at the top. Written atomically.
void write_kalibr_imu_yaml(const Icm20602Params& imu, double update_rate_hz,
                           const std::string& path, const std::string& comment = "");

}  // namespace armtwin::sim::sensors
