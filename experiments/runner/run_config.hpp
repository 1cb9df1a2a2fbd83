// What a run needs beyond the truth: the sensor chips, the firmware's fusion parameters and the
// scoring window, read from a scenario's [sensors], [fusion], [clocks] and [scoring] tables.
#pragma once

#include "experiments/scenario/scenario.hpp"
#include "experiments/scoring/metrics.hpp"
#include "firmware/ports/host/simulated_system.hpp"

#include <string>

namespace armtwin::experiments {

struct RunConfig {
  firmware::host::SimulatedSystemParams system;  // chips and firmware of both nodes, seeded
  Window window;  // [scoring] window: where the errors are scored (default: all)
  double settle_band_rad = 0.5 * 3.14159265358979323846 / 180.0;  // rig settling band
};

// Reads the later-stage tables of a scenario (docs/scenarios.md):
//   [sensors.icm20602], [sensors.ak8975]: both nodes' chips (sim/sensors parameter keys);
//   [sensors.upper_arm.icm20602] etc.: one node's chip on top of those;
//   [fusion]: kp, ki, declination (default: the scenario field's), use_magnetometer,
//             ekf_q (rad^2/s, three numbers), ekf_r0 (rad^2), r_accel_gain, r_accel_deadzone,
//             calibration (static period, time), level_calibration (the node lies level at
//             power-up: its horizontal specific force is taken as accelerometer offset);
//             algorithm ("mahony_ekf", "mahony", "madgwick", "vqf": the filter the nodes run;
//             declination and use_magnetometer hold for each), madgwick_beta (angular rate),
//             madgwick_zeta (rad/s^2), vqf_tau_acc, vqf_tau_mag (times),
//             vqf_motion_bias_estimation, vqf_rest_bias_estimation, vqf_mag_disturbance_rejection;
//   [clocks]: master_ppm, slave_ppm (frequency error, fixed), master_ppm_std, slave_ppm_std
//             (drawn per seed), *_drift_ppm_per_s, *_random_walk_ppm_per_sqrt_s (plain numbers),
//             *_offset (time: node time minus true time at power-up), sync_rate ("1 Hz" or
//             "off": the slave's first sync only), pairing ("latest", "same_instant");
//   [scoring]: window = ["10 s", "15 s"], settle_band (angle).
RunConfig load_run_config(const Scenario& sc);

// A fusion file (a [fusion] table: best.toml of `armtwin tune`, `--fusion FILE`) read into both
// nodes' Mahony-EKF parameters on top of the scenario's [fusion]; ScenarioError on bad input.
void apply_fusion_file(const std::string& path, RunConfig& rc);

// The declination of a field given in W (ENU): the angle from geographic north (+y) to the
// field's horizontal part, positive towards east (+x) [rad].
double field_declination_rad(const Eigen::Vector3d& m_W_uT);

}  // namespace armtwin::experiments
