// The tuned parameters: a [fusion] key with bounds and log scaling, how a key's value is set in
// and read from a parameter set, and the unit cube the search walks. The keys are the [fusion]
// table's own (firmware/tools/fusion_file.hpp: fusion_keys() and filter_keys()): a vector key
// takes all three angles or one of them as "<key>.roll" / ".pitch" / ".yaw".
#pragma once

#include "firmware/tools/fusion_file.hpp"
#include "fusion/mahony_ekf.hpp"

#include <string>
#include <vector>

namespace armtwin::experiments::tuning {

// One tuned fusion parameter. Keys: kp, ki, r_accel_gain, r_accel_deadzone, ekf_q, ekf_r0 (all
// three angles set to the one value), ekf_q.roll / .pitch / .yaw, ekf_r0.roll / .pitch / .yaw.
struct ParamSpec {
  std::string key;
  double min = 0.0, max = 1.0;  // bounds, in the parameter's own unit (docs/tuning.md)
  bool log = false;             // searched in log(value): needs min > 0
  double initial = 0.0;         // start when the grid is off; default: the middle of the range
  bool has_initial = false;
};

// Throws std::invalid_argument for an unknown key.
void apply_param(fusion::MahonyEkfParams<float>& p, const std::string& key, double value);
double get_param(const fusion::MahonyEkfParams<float>& p, const std::string& key);
bool is_param_key(const std::string& key);
// A key of another filter (Madgwick, VQF: fusion_file's filter_keys()) that can be tuned: a number
// or quantity, tuned in its SI unit.
bool is_filter_param_key(const std::string& key);
// Sets `key` in s: a Mahony-EKF key (apply_param on s.mahony_ekf) or another filter's.
void apply_filter_param(fusion::FilterSettings<float>& s, const std::string& key, double value);
double get_filter_param(const fusion::FilterSettings<float>& s, const std::string& key);

// The Mahony-EKF [fusion] key a tuned key sets ("ekf_q.pitch" -> ekf_q); null if it is none.
const firmware::tools::FusionKey* tuned_fusion_key(const std::string& key);

// True if no parameter changes Mahony (only EKF keys are tuned), so a MahonyCache per stream
// serves every point.
bool tunes_only_ekf(const std::vector<ParamSpec>& params);

// The [fusion] lines of the tuned keys with their values in s, each key once in the order of
// `params` (a vector key with all three angles).
std::string fusion_table_lines(const std::vector<ParamSpec>& params,
                               const fusion::FilterSettings<float>& s);

// The SI unit a tuned key's values are in, as the filters' field tables give it ("rad/s",
// "rad^2", "" for a ratio or gain without one); "" for an unknown key.
std::string param_unit(const std::string& key);
// The key with its unit as an output column's name: "kp_rad_s", "ekf_r0.pitch_rad2",
// "r_accel_gain" (no unit). '/' becomes '_', '^' is dropped: "rad^2/s" -> "rad2_s".
std::string param_column(const std::string& key);

// Unit cube [0,1]^d <-> parameter values (linear or logarithmic per dimension).
double to_value(const ParamSpec& s, double u);
double to_unit(const ParamSpec& s, double value);

}  // namespace armtwin::experiments::tuning
