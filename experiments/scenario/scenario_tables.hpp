// The scenario loader's parts, one file per job: scenario.cpp reads [scenario] and [truth] and
// puts a Scenario together, truth_tables.cpp the mounts, the rig and the motion, world_tables.cpp
// [wear] and [disturbances]. Each reader checks its table's keys and values and throws
// ScenarioError naming the file, line and key.
#pragma once

#include "experiments/scenario/scenario.hpp"
#include "models/arm_model.hpp"

#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

namespace armtwin::experiments::scenario_tables {

inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Texts of values in messages: "12.5 deg", "0.25 s", "... is longer than a run may last".
std::string deg_text(double rad);
std::string seconds_text(double s);
std::string longer_than_a_run(double s);

// A time key: not negative (`positive`: above 0) and no longer than a run may last.
double read_time(TableReader& t, std::string_view key, std::optional<double> fallback,
                 bool positive);
// A quantity key above 0 (read_positive) or not below 0 (read_non_negative).
double read_positive(TableReader& t, std::string_view key, Dimension d, double fallback);
double read_non_negative(TableReader& t, std::string_view key, Dimension d, double fallback);
// An integer key within [lo, hi], checked before it is narrowed.
int read_int(TableReader& t, std::string_view key, int64_t fallback, int64_t lo, int64_t hi);

// [truth.mount.<node>]: a node's mount. On the arm `segment_m` is the segment's length (proximal
// to distal joint) from the URDF; on the rig (null) there is no segment.
models::NodeMount read_mount(TableReader t, models::NodeMount m, const double* segment_m,
                             const std::string& urdf_path);
// [truth.rig]: the stepper rig.
models::RigParams read_rig(TableReader t, models::RigParams r);
// [motion]: the arm's or the rig's motion (`arm` null on the rig).
sim::MotionSpec read_motion(TableReader t, sim::SceneKind scene, const models::ArmModel* arm,
                            uint64_t scenario_seed);

// [disturbances] over a run of `run_s` whose truth is sampled at `rate_hz`.
sim::world::DisturbanceParams read_disturbances(TableReader t, double run_s, double rate_hz);
// [wear]: the nodes strapped on the arm, for `motion` over a run of `run_s`.
sim::world::WearParams read_wear(TableReader t, const sim::MotionSpec& motion, double run_s);

}  // namespace armtwin::experiments::scenario_tables
