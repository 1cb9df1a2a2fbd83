// What the scenario reader (experiments/scenario/scenario.cpp, parse_scenario) must do with any
// text, as one function shared by the libFuzzer target (clang, sanitizers) and the corpus replay in
// the normal suite (g++): either throw ScenarioError naming the file (and line and key), or return
// a scenario the truth generator can run: every number finite, the run between one sample and
// kMaxRunDurationS long. The input is the scenario text; the arm is the shipped models/arm.urdf
// unless the text names another file.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <variant>

#include "experiments/scenario/scenario.hpp"
#include "tests/support/fuzz_contract.hpp"

namespace armtwin::experiments::fuzz {

inline const std::string kScenarioPath = "fuzz.toml";

inline bool finite(double v) {
  return std::isfinite(v);
}
template <class Derived>
bool finite(const Eigen::MatrixBase<Derived>& v) {
  return v.allFinite();
}

// "" when the scenario is one the truth generator can run; else the first problem.
inline std::string check_scenario(const Scenario& sc) {
  const sim::TruthConfig& tc = sc.truth;
  if (!(finite(tc.rate_hz) && tc.rate_hz > 0.0)) return "truth rate not finite and positive";
  if (!(finite(tc.physics_dt_s) && tc.physics_dt_s >= 0.0)) return "physics_dt not finite, >= 0";
  if (!finite(tc.m_W_uT)) return "field_W not finite";
  if (!(finite(tc.control_bandwidth_hz) && tc.control_bandwidth_hz > 0.0))
    return "control_bandwidth not finite and positive";
  if (!(finite(tc.duration_s) && tc.duration_s >= 0.0)) return "duration not finite, >= 0";
  const double run_s = run_duration_s(sc);
  if (!(finite(run_s) && run_s > 0.0 && run_s <= kMaxRunDurationS))
    return "run duration " + std::to_string(run_s) + " s outside (0, kMaxRunDurationS]";
  if (std::llround(run_s * tc.rate_hz) < 1) return "the run has no sample";
  const double motion_s =
      sim::motion_duration_s(tc.motion, tc.scene == sim::SceneKind::kRig ? &tc.rig : nullptr);
  if (!(finite(motion_s) && motion_s >= 0.0)) return "motion duration not finite, >= 0";
  for (const models::NodeMount* m : {&tc.scene_options.upper_arm, &tc.scene_options.forearm})
    if (!finite(m->proximal_offset_m) || !finite(m->offset_m) || !finite(m->misalignment_rpy_rad))
      return "a node mount is not finite";
  const models::RigParams& r = tc.rig;
  if (!finite(r.platform_mass_kg) || !finite(r.platform_size_m) ||
      !finite(r.platform_inertia_kgm2) || !finite(r.upper_arm_node_m) ||
      !finite(r.forearm_node_m) || !finite(r.stepper.full_step_deg) ||
      !finite(r.stepper.holding_torque_Nm) || !finite(r.stepper.rotor_inertia_kgm2) ||
      !finite(r.stepper.damping_Nms))
    return "a rig parameter is not finite";
  std::string motion_problem;
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        auto angles = [&](const sim::JointAngles& q) {
          for (const auto& [name, v] : q)
            if (!finite(v)) motion_problem = "motion angle " + name + " not finite";
        };
        if constexpr (std::is_same_v<M, sim::Rest>) {
          angles(m.pose);
        } else if constexpr (std::is_same_v<M, sim::Hold>) {
          angles(m.q_rad);
        } else if constexpr (std::is_same_v<M, sim::ElbowRamp>) {
          angles(m.base_pose);
          if (!finite(m.rate_rad_s) || !finite(m.from_rad) || !finite(m.to_rad) ||
              !finite(m.blend_s))
            motion_problem = "elbow_ramp parameter not finite";
        } else if constexpr (std::is_same_v<M, sim::SmoothRandom>) {
          angles(m.fixed);
          if (!finite(m.bandwidth_hz) || !finite(m.max_rate_rad_s) || !finite(m.margin_rad) ||
              !finite(m.fade_in_s) || !finite(m.lead_in_s))
            motion_problem = "random motion parameter not finite";
        } else {
          if (!finite(m.amplitude_rad) || !finite(m.max_step_rate_hz) ||
              !finite(m.accel_steps_s2) || !finite(m.dwell_s))
            motion_problem = "rig_swing parameter not finite";
        }
      },
      tc.motion);
  return motion_problem;
}

// Runs one input through parse_scenario. Returns "" if it kept its contract, else what broke.
inline std::string check_scenario_text(const uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  return test::reader_contract<ScenarioError>(
      "ScenarioError", "", [&] { return parse_scenario(text, kScenarioPath); },
      [](const ScenarioError& e) -> std::string {
        if (e.file() != kScenarioPath)
          return "ScenarioError names " + e.file() + ", not the scenario";
        if (std::string(e.what()).rfind(kScenarioPath + ":", 0) != 0)
          return std::string("ScenarioError not naming the scenario: ") + e.what();
        return {};
      },
      check_scenario);
}

}  // namespace armtwin::experiments::fuzz
