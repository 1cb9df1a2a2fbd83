// Motion specifications: what the arm's joints or the rig's stepper are asked to do. Plain structs;
// the physics realises them (computed-torque control for the arm, the stepper's torque law for the
// rig). All angles in rad, times in s. Joint maps are keyed by the names in models/arm_model.hpp;
// a joint not named stays at 0.
#pragma once

#include "models/arm_model.hpp"
#include "models/scene.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <variant>

namespace armtwin::sim {

using JointAngles = std::map<std::string, double>;  // joint name -> angle [rad]

// Stay still (arm: at `pose`; rig: at 0).
struct Rest {
  double duration_s = 10.0;
  JointAngles pose;
};

// Hold the given joint angles from t = 0 (the goniometer trials).
struct Hold {
  JointAngles q_rad;
  double duration_s = 10.0;
};

// Constant-rate elbow bending (Table 1: 3/5/10/15/20 deg/s) between two holds. The rate is reached
// and left through C2 smoothstep blends of blend_s, so the motion has continuous acceleration.
struct ElbowRamp {
  double rate_rad_s = 0.0872664626;  // |d elbow / dt| while cruising (5 deg/s)
  double from_rad = 0.0;
  double to_rad = 2.0943951024;  // 120 deg
  double hold_before_s = 2.0;
  double hold_after_s = 2.0;
  double blend_s = 0.2;
  JointAngles base_pose;  // the other joints (elbow entry ignored)
};

// Smooth random motion within the joint limits: per joint a sum of `components` sinusoids with
// random frequencies in [0.1, bandwidth_hz] and random phases, centred mid-range, its amplitude
// the smaller of (half the range - margin) and what keeps |rate| <= max_rate_rad_s.
struct SmoothRandom {
  uint64_t seed = 1;
  double duration_s = 30.0;
  double bandwidth_hz = 1.0;
  double max_rate_rad_s = 1.0471975512;  // 60 deg/s
  double margin_rad = 0.0872664626;      // 5 deg kept off each limit
  int components = 4;
  JointAngles fixed;  // joints listed here are held at the given angle instead of moving
  // Stillness first (mid-range pose), so the nodes can boot and calibrate, then the motion fades
  // in over fade_in_s (a quintic envelope keeps the reference C2; the rate cap holds after it).
  double lead_in_s = 0.0;
  double fade_in_s = 2.0;
};

// The paper's dynamic test: the platform turned 0 -> +amplitude -> 0, `cycles` times, with a dwell
// at each end. The stepper driver follows a trapezoidal step-rate profile (microsteps per second).
struct RigSwing {
  double amplitude_rad = 0.5235987756;  // 30 deg (rounded to the nearest microstep)
  int cycles = 8;
  double dwell_s = 0.5;             // at each end, and before the first move
  double max_step_rate_hz = 400.0;  // microsteps per second at cruise
  double accel_steps_s2 = 2000.0;   // step-rate ramp [microsteps/s^2]
  double lead_in_s = 0.0;  // extra stillness before the first dwell (power-up, calibration)
};

using MotionSpec = std::variant<Rest, Hold, ElbowRamp, SmoothRandom, RigSwing>;

// Natural length of a motion [s]. RigSwing needs the rig's stepper (nullptr: default stepper).
double motion_duration_s(const MotionSpec& motion, const models::RigParams* rig = nullptr);

// Throws std::invalid_argument naming the field (and for joints the joint and the limit in deg)
// if the motion is not possible: unknown joint, angle outside the limits, rate <= 0, ...
// `arm` is required for arm motions; `rig` for RigSwing (pass nullptr for the other).
void validate_motion(const MotionSpec& motion, const models::ArmModel* arm,
                     const models::RigParams* rig);

// Trapezoidal move of a stepper: position in microsteps as a function of time.
struct TrapezoidMove {
  double steps = 0.0;  // length of the move [microsteps], >= 0
  double v_max = 0.0;  // [microsteps/s]
  double accel = 0.0;  // [microsteps/s^2]
  double duration_s() const;
  double position(double t_s) const;  // continuous position [microsteps], clamped to [0, steps]
};

}  // namespace armtwin::sim
