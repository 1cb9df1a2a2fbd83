#include "experiments/scenario/scenario.hpp"

#include "models/arm_model.hpp"

#include <filesystem>
#include <numbers>

namespace armtwin::experiments {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string deg_text(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g deg", rad * kRadToDeg);
  return buf;
}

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

models::NodeMount read_mount(TableReader t, models::NodeMount m) {
  m.proximal_offset_m = t.quantity("proximal_offset", Dimension::kLength, m.proximal_offset_m);
  m.offset_m = t.vector3("offset", Dimension::kLength, m.offset_m);
  m.misalignment_rpy_rad = t.vector3("misalignment_rpy", Dimension::kAngle, m.misalignment_rpy_rad);
  t.finish();
  return m;
}

models::RigParams read_rig(TableReader t, models::RigParams r) {
  const std::string axis = t.choice("axis", {"x", "y", "z"}, "z");
  r.axis = axis == "x"   ? models::RigAxis::kX
           : axis == "y" ? models::RigAxis::kY
                         : models::RigAxis::kZ;
  r.platform_mass_kg = t.quantity("platform_mass", Dimension::kMass, r.platform_mass_kg);
  r.platform_size_m = t.vector3("platform_size", Dimension::kLength, r.platform_size_m);
  r.platform_inertia_kgm2 =
      t.quantity("platform_inertia", Dimension::kInertia, r.platform_inertia_kgm2);
  r.upper_arm_node_m = t.vector3("upper_arm_node", Dimension::kLength, r.upper_arm_node_m);
  r.forearm_node_m = t.vector3("forearm_node", Dimension::kLength, r.forearm_node_m);
  if (auto s = t.sub("stepper")) {
    auto& p = r.stepper;
    p.full_step_deg =
        s->quantity("full_step", Dimension::kAngle, p.full_step_deg / kRadToDeg) * kRadToDeg;
    p.microsteps = static_cast<int>(s->integer("microsteps", p.microsteps));
    if (p.microsteps < 1 || p.microsteps > 256) s->fail("microsteps", "must be in 1..256");
    p.rotor_teeth = static_cast<int>(s->integer("rotor_teeth", p.rotor_teeth));
    if (p.rotor_teeth < 1) s->fail("rotor_teeth", "must be positive");
    p.holding_torque_Nm = s->quantity("holding_torque", Dimension::kTorque, p.holding_torque_Nm);
    if (p.holding_torque_Nm <= 0) s->fail("holding_torque", "must be positive");
    p.rotor_inertia_kgm2 = s->quantity("rotor_inertia", Dimension::kInertia, p.rotor_inertia_kgm2);
    if (p.rotor_inertia_kgm2 <= 0) s->fail("rotor_inertia", "must be positive");
    p.damping_Nms = s->quantity("damping", Dimension::kRotaryDamping, p.damping_Nms);
    if (p.damping_Nms < 0) s->fail("damping", "must not be negative");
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
  sim::MotionSpec out;
  if (kind == "rest") {
    sim::Rest m;
    m.duration_s = t.quantity("duration", Dimension::kTime, m.duration_s);
    m.pose = joints("pose");
    out = m;
  } else if (kind == "hold") {
    sim::Hold m;
    m.duration_s = t.quantity("duration", Dimension::kTime, m.duration_s);
    m.q_rad = joints("joints");
    out = m;
  } else if (kind == "elbow_ramp") {
    sim::ElbowRamp m;
    m.rate_rad_s = t.quantity("rate", Dimension::kAngularRate, m.rate_rad_s);
    if (m.rate_rad_s <= 0) t.fail("rate", "must be positive");
    m.from_rad = t.quantity("from", Dimension::kAngle, m.from_rad);
    check_joint_range(t, "from", m.from_rad, *arm, "elbow_flexion");
    m.to_rad = t.quantity("to", Dimension::kAngle, m.to_rad);
    check_joint_range(t, "to", m.to_rad, *arm, "elbow_flexion");
    m.hold_before_s = t.quantity("hold_before", Dimension::kTime, m.hold_before_s);
    m.hold_after_s = t.quantity("hold_after", Dimension::kTime, m.hold_after_s);
    m.blend_s = t.quantity("blend", Dimension::kTime, m.blend_s);
    m.base_pose = joints("pose");
    out = m;
  } else if (kind == "random") {
    sim::SmoothRandom m;
    m.seed = static_cast<uint64_t>(t.integer("seed", static_cast<int64_t>(scenario_seed)));
    m.duration_s = t.quantity("duration", Dimension::kTime, m.duration_s);
    m.bandwidth_hz = t.quantity("bandwidth", Dimension::kFrequency, m.bandwidth_hz);
    m.max_rate_rad_s = t.quantity("max_rate", Dimension::kAngularRate, m.max_rate_rad_s);
    m.margin_rad = t.quantity("margin", Dimension::kAngle, m.margin_rad);
    m.components = static_cast<int>(t.integer("components", m.components));
    if (m.components < 1 || m.components > 64) t.fail("components", "must be in 1..64");
    m.fixed = joints("fixed");
    m.lead_in_s = t.quantity("lead_in", Dimension::kTime, m.lead_in_s);
    m.fade_in_s = t.quantity("fade_in", Dimension::kTime, m.fade_in_s);
    out = m;
  } else {
    sim::RigSwing m;
    m.amplitude_rad = t.quantity("amplitude", Dimension::kAngle, m.amplitude_rad);
    m.cycles = static_cast<int>(t.integer("cycles", m.cycles));
    if (m.cycles < 1) t.fail("cycles", "must be at least 1");
    m.dwell_s = t.quantity("dwell", Dimension::kTime, m.dwell_s);
    m.max_step_rate_hz = t.quantity("max_step_rate", Dimension::kStepRate, m.max_step_rate_hz);
    m.accel_steps_s2 = t.quantity("step_accel", Dimension::kStepAccel, m.accel_steps_s2);
    m.lead_in_s = t.quantity("lead_in", Dimension::kTime, m.lead_in_s);
    out = m;
  }
  t.finish();
  return out;
}

Scenario read(const toml::table& root_table, const std::string& path) {
  Scenario sc;
  sc.path = path;
  sc.source = root_table;
  TableReader root(root_table, path, "");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();

  auto meta = root.sub("scenario");
  if (!meta) root.fail("", "missing the [scenario] table");
  sc.name = meta->string("name", std::filesystem::path(path).stem().string());
  sc.description = meta->string("description", "");
  const int64_t seed = meta->integer("seed", 1);
  if (seed < 0) meta->fail("seed", "must not be negative");
  sc.seed = static_cast<uint64_t>(seed);
  const double duration = meta->quantity("duration", Dimension::kTime, 0.0);
  if (duration < 0) meta->fail("duration", "must not be negative");
  meta->finish();

  auto& tc = sc.truth;
  tc.duration_s = duration;
  auto truth = root.sub("truth");
  if (!truth) root.fail("", "missing the [truth] table");
  const std::string scene = truth->choice("scene", {"arm", "rig"});
  tc.scene = scene == "arm" ? sim::SceneKind::kArm : sim::SceneKind::kRig;
  if (truth->has("urdf")) {
    // Relative paths are taken from the working directory first (the repo root for the shipped
    // scenarios), then from the scenario file's directory.
    std::string urdf = truth->string("urdf");
    if (!std::filesystem::exists(urdf) && std::filesystem::exists(base / urdf))
      urdf = (base / urdf).string();
    if (!std::filesystem::exists(urdf)) truth->fail("urdf", "no such file: " + urdf);
    tc.arm_urdf_path = urdf;
  } else if (!std::filesystem::exists(tc.arm_urdf_path)) {
    // The default model, found from the source tree when run from elsewhere.
    tc.arm_urdf_path = std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf";
  }
  tc.rate_hz = truth->quantity("rate", Dimension::kFrequency, tc.rate_hz);
  if (tc.rate_hz <= 0) truth->fail("rate", "must be positive");
  tc.physics_dt_s = truth->quantity("physics_dt", Dimension::kTime, tc.physics_dt_s);
  tc.m_W_uT = truth->vector3("field_W", Dimension::kMagneticField, tc.m_W_uT);
  tc.scene_options.magnetic_W_uT = tc.m_W_uT;
  tc.control_bandwidth_hz =
      truth->quantity("control_bandwidth", Dimension::kFrequency, tc.control_bandwidth_hz);
  if (auto mounts = truth->sub("mount")) {
    if (auto m = mounts->sub("upper_arm"))
      tc.scene_options.upper_arm = read_mount(*m, tc.scene_options.upper_arm);
    if (auto m = mounts->sub("forearm"))
      tc.scene_options.forearm = read_mount(*m, tc.scene_options.forearm);
    mounts->finish();
  }
  if (auto rig = truth->sub("rig")) {
    if (tc.scene != sim::SceneKind::kRig) rig->fail("", "[truth.rig] given but scene is \"arm\"");
    tc.rig = read_rig(*rig, tc.rig);
  }
  truth->finish();

  std::optional<models::ArmModel> arm;
  if (tc.scene == sim::SceneKind::kArm) {
    try {
      arm = models::load_arm_urdf(tc.arm_urdf_path);
    } catch (const models::ModelError& e) {
      truth->fail("urdf", e.what());
    }
  }
  auto motion = root.sub("motion");
  if (!motion) root.fail("", "missing the [motion] table");
  tc.motion = read_motion(*motion, tc.scene, arm ? &*arm : nullptr, sc.seed);
  try {
    sim::validate_motion(tc.motion, arm ? &*arm : nullptr,
                         tc.scene == sim::SceneKind::kRig ? &tc.rig : nullptr);
  } catch (const std::invalid_argument& e) {
    motion->fail("", e.what());
  }
  // The stages after the truth (sensors, fusion, scoring) read their own tables; until then they
  // are accepted here and checked by their loaders.
  for (const char* later : {"sensors", "fusion", "scoring"}) (void)root.sub(later);
  root.finish();
  return sc;
}

}  // namespace

Scenario parse_scenario(std::string_view toml_text, const std::string& path) {
  toml::table t;
  try {
    t = toml::parse(toml_text, std::string_view(path));
  } catch (const toml::parse_error& e) {
    throw ScenarioError(path, static_cast<int>(e.source().begin.line),
                        static_cast<int>(e.source().begin.column), "",
                        std::string(e.description()));
  }
  return read(t, path);
}

Scenario load_scenario(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ScenarioError(path, 0, 0, "", "no such scenario file");
  return read(parse_toml_file(path), path);
}

}  // namespace armtwin::experiments
