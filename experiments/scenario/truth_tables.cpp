// [truth.mount], [truth.rig] and [motion] of a scenario file (docs/scenarios.md).
#include "experiments/scenario/scenario_tables.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <variant>

namespace armtwin::experiments::scenario_tables {
namespace {

// Joint angles from a table { joint = "angle" }, each checked against the arm's limits at its line.
sim::JointAngles read_joint_angles(TableReader t, const models::ArmModel& arm) {
  sim::JointAngles out;
  for (const auto& key : t.keys()) {
    const int idx = arm.joint_index(key);
    if (idx < 0) {
      std::string names;
      for (const auto& j : models::kArmJointNames)
        names += (names.empty() ? "" : ", ") + std::string(j);
      t.fail(key, "not a joint of " + arm.source_path + "; joints are: " + names);
    }
    const double q = t.quantity(key, Dimension::kAngle);
    const auto& j = arm.joints[static_cast<size_t>(idx)];
    if (q < j.lower_rad || q > j.upper_rad) {
      t.fail(key, deg_text(q) + " is outside the joint's range [" + deg_text(j.lower_rad) + ", " +
                      deg_text(j.upper_rad) + "] in " + arm.source_path);
    }
    out[key] = q;
  }
  return out;
}

// Checks one joint angle that is not given through a joint table (e.g. elbow_ramp's from/to).
void check_joint_range(TableReader& t, std::string_view key, double q, const models::ArmModel& arm,
                       std::string_view joint) {
  const auto& j = arm.joints[static_cast<size_t>(arm.joint_index(joint))];
  if (q < j.lower_rad || q > j.upper_rad) {
    t.fail(key, deg_text(q) + " is outside the range of " + std::string(joint) + " [" +
                    deg_text(j.lower_rad) + ", " + deg_text(j.upper_rad) + "] in " +
                    arm.source_path);
  }
}

// The most a node may sit off its site [m]: it is strapped on the segment, whose radius is a few
// centimetres.
constexpr double kMaxMountOffsetM = 0.2;

}  // namespace

// A node's mount. On the arm `segment_m` is the segment's length (proximal to distal joint) from
// the URDF; on the rig (null) there is no segment and proximal_offset has no meaning.
models::NodeMount read_mount(TableReader t, models::NodeMount m, const double* segment_m,
                             const std::string& urdf) {
  if (!segment_m && t.has("proximal_offset"))
    t.fail("proximal_offset", "has no meaning on the rig (a node there is placed by offset)");
  m.proximal_offset_m = t.quantity("proximal_offset", Dimension::kLength, m.proximal_offset_m);
  if (segment_m && (m.proximal_offset_m < 0 || m.proximal_offset_m > *segment_m)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%.6g m does not lie on the segment: it must be in [0 m, %.6g m], the segment's "
                  "length in %s",
                  m.proximal_offset_m, *segment_m, urdf.c_str());
    t.fail("proximal_offset", buf);
  }
  m.offset_m = t.vector3("offset", Dimension::kLength, m.offset_m);
  if (m.offset_m.norm() > kMaxMountOffsetM) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "|offset| = %.6g m puts the node off the segment: at most %.6g m from its site",
                  m.offset_m.norm(), kMaxMountOffsetM);
    t.fail("offset", buf);
  }
  m.misalignment_rpy_rad = t.vector3("misalignment_rpy", Dimension::kAngle, m.misalignment_rpy_rad);
  if ((m.misalignment_rpy_rad.array().abs() > std::numbers::pi + 1e-12).any())
    t.fail("misalignment_rpy", "each angle must be within [-180 deg, 180 deg]");
  t.finish();
  return m;
}

models::RigParams read_rig(TableReader t, models::RigParams r) {
  const std::string axis = t.choice("axis", {"x", "y", "z"}, "z");
  r.axis = axis == "x"   ? models::RigAxis::kX
           : axis == "y" ? models::RigAxis::kY
                         : models::RigAxis::kZ;
  r.platform_mass_kg = t.quantity("platform_mass", Dimension::kMass, r.platform_mass_kg);
  if (!(r.platform_mass_kg > 0)) t.fail("platform_mass", "must be positive");
  r.platform_size_m = t.vector3("platform_size", Dimension::kLength, r.platform_size_m);
  if (!(r.platform_size_m.array() > 0).all())
    t.fail("platform_size", "each of the three lengths must be positive");
  r.platform_inertia_kgm2 =
      t.quantity("platform_inertia", Dimension::kInertia, r.platform_inertia_kgm2);
  if (t.has("platform_inertia") && !(r.platform_inertia_kgm2 > 0))
    t.fail("platform_inertia", "must be positive (leave it out to take it from mass and size)");
  r.upper_arm_node_m = t.vector3("upper_arm_node", Dimension::kLength, r.upper_arm_node_m);
  r.forearm_node_m = t.vector3("forearm_node", Dimension::kLength, r.forearm_node_m);
  for (const char* key : {"upper_arm_node", "forearm_node"}) {
    const Eigen::Vector3d& p = key[0] == 'u' ? r.upper_arm_node_m : r.forearm_node_m;
    const Eigen::Vector3d half = 0.5 * r.platform_size_m;
    if ((p.array().abs() > half.array() + kMaxMountOffsetM).any())
      t.fail(key,
             "lies off the platform: |x|, |y|, |z| must be within half of platform_size "
             "plus 0.2 m");
  }
  if (auto s = t.sub("stepper")) {
    auto& p = r.stepper;
    p.full_step_deg =
        s->quantity("full_step", Dimension::kAngle, p.full_step_deg / kRadToDeg) * kRadToDeg;
    if (!(p.full_step_deg > 0) || p.full_step_deg > 90)
      s->fail("full_step", "must be in (0 deg, 90 deg]");
    p.microsteps = read_int(*s, "microsteps", p.microsteps, 1, 256);
    p.rotor_teeth = read_int(*s, "rotor_teeth", p.rotor_teeth, 1, 1000);
    p.holding_torque_Nm =
        read_positive(*s, "holding_torque", Dimension::kTorque, p.holding_torque_Nm);
    p.rotor_inertia_kgm2 =
        read_positive(*s, "rotor_inertia", Dimension::kInertia, p.rotor_inertia_kgm2);
    p.damping_Nms = read_non_negative(*s, "damping", Dimension::kRotaryDamping, p.damping_Nms);
    s->finish();
  }
  t.finish();
  return r;
}

sim::MotionSpec read_motion(TableReader t, sim::SceneKind scene, const models::ArmModel* arm,
                            uint64_t scenario_seed) {
  const std::string kind = t.choice("kind", {"rest", "hold", "elbow_ramp", "random", "rig_swing"});
  const bool rig_motion = kind == "rig_swing";
  if (rig_motion != (scene == sim::SceneKind::kRig) && kind != "rest") {
    t.fail("kind", "motion \"" + kind + "\" needs the " + (rig_motion ? "rig" : "arm") +
                       " scene; [truth] scene says otherwise");
  }
  auto joints = [&](std::string_view key) {
    sim::JointAngles q;
    if (auto sub = t.sub(key)) {
      if (!arm) sub->fail("", "joint angles need the arm scene");
      q = read_joint_angles(*sub, *arm);
      sub->finish();
    }
    return q;
  };
  auto positive = [&](std::string_view key, double v) {
    if (!(v > 0)) t.fail(key, "must be positive");
    return v;
  };
  sim::MotionSpec out;
  if (kind == "rest") {
    sim::Rest m;
    m.duration_s = read_time(t, "duration", m.duration_s, true);
    m.pose = joints("pose");
    out = m;
  } else if (kind == "hold") {
    sim::Hold m;
    m.duration_s = read_time(t, "duration", m.duration_s, true);
    m.q_rad = joints("joints");
    out = m;
  } else if (kind == "elbow_ramp") {
    sim::ElbowRamp m;
    m.rate_rad_s = positive("rate", t.quantity("rate", Dimension::kAngularRate, m.rate_rad_s));
    m.from_rad = t.quantity("from", Dimension::kAngle, m.from_rad);
    check_joint_range(t, "from", m.from_rad, *arm, "elbow_flexion");
    m.to_rad = t.quantity("to", Dimension::kAngle, m.to_rad);
    check_joint_range(t, "to", m.to_rad, *arm, "elbow_flexion");
    m.hold_before_s = read_time(t, "hold_before", m.hold_before_s, false);
    m.hold_after_s = read_time(t, "hold_after", m.hold_after_s, false);
    m.blend_s = read_time(t, "blend", m.blend_s, true);
    m.base_pose = joints("pose");
    out = m;
  } else if (kind == "random") {
    sim::SmoothRandom m;
    const int64_t seed = t.integer("seed", static_cast<int64_t>(scenario_seed));
    if (seed < 0) t.fail("seed", "must not be negative");
    m.seed = static_cast<uint64_t>(seed);
    m.duration_s = read_time(t, "duration", m.duration_s, true);
    m.bandwidth_hz = t.quantity("bandwidth", Dimension::kFrequency, m.bandwidth_hz);
    if (!(m.bandwidth_hz >= 0.1)) t.fail("bandwidth", "must be at least 0.1 Hz");
    m.max_rate_rad_s =
        positive("max_rate", t.quantity("max_rate", Dimension::kAngularRate, m.max_rate_rad_s));
    m.margin_rad = read_non_negative(t, "margin", Dimension::kAngle, m.margin_rad);
    m.components = read_int(t, "components", m.components, 1, 32);
    m.fixed = joints("fixed");
    m.lead_in_s = read_time(t, "lead_in", m.lead_in_s, false);
    m.fade_in_s = read_time(t, "fade_in", m.fade_in_s, m.lead_in_s > 0);
    if (m.lead_in_s >= m.duration_s)
      t.fail(t.has("lead_in") ? "lead_in" : "duration", "lead_in must be shorter than duration");
    out = m;
  } else {
    sim::RigSwing m;
    m.amplitude_rad =
        positive("amplitude", t.quantity("amplitude", Dimension::kAngle, m.amplitude_rad));
    if (m.amplitude_rad > std::numbers::pi + 1e-12)
      t.fail("amplitude", deg_text(m.amplitude_rad) + " exceeds 180 deg");
    m.cycles = read_int(t, "cycles", m.cycles, 1, 1'000'000);
    m.dwell_s = read_time(t, "dwell", m.dwell_s, false);
    m.max_step_rate_hz = positive(
        "max_step_rate", t.quantity("max_step_rate", Dimension::kStepRate, m.max_step_rate_hz));
    m.accel_steps_s2 =
        positive("step_accel", t.quantity("step_accel", Dimension::kStepAccel, m.accel_steps_s2));
    m.lead_in_s = read_time(t, "lead_in", m.lead_in_s, false);
    out = m;
  }
  t.finish();
  return out;
}

}  // namespace armtwin::experiments::scenario_tables
