#include "experiments/scenario/scenario.hpp"

#include "models/arm_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <utility>
#include <variant>

namespace armtwin::experiments {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// The largest field_W [uT]: ten times the AK8975's range; the Earth's field is 25 to 65 uT.
constexpr double kMaxFieldUT = 10000.0;
// control_bandwidth times the physics step at most: the computed-torque PD loop (w = 2 pi f) is
// stable up to about f dt = 0.1 (measured: stable at 500 Hz, unstable at 700 Hz with 0.25 ms);
// 0.02 keeps a margin of five.
constexpr double kMaxBandwidthTimesStep = 0.02;
// The fastest steady strap creep [rad/s]: 10 deg/s turns the node a full circle in 36 s.
constexpr double kMaxSlipRateRadS = 10.0 * std::numbers::pi / 180.0;

std::string deg_text(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g deg", rad * kRadToDeg);
  return buf;
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", s);
  return buf;
}

std::string longer_than_a_run(double s) {
  return seconds_text(s) + " is longer than a run may last (at most " +
         seconds_text(kMaxRunDurationS) + ", one day)";
}

// A time key: not negative (`positive`: above 0) and no longer than a run may last.
double read_time(TableReader& t, std::string_view key, std::optional<double> fallback,
                 bool positive) {
  const double v = t.quantity(key, Dimension::kTime, fallback);
  if (positive ? !(v > 0) : v < 0)
    t.fail(key, positive ? "must be positive" : "must not be negative");
  if (v > kMaxRunDurationS) t.fail(key, longer_than_a_run(v));
  return v;
}

// An integer key within [lo, hi], checked before it is narrowed.
int read_int(TableReader& t, std::string_view key, int64_t fallback, int64_t lo, int64_t hi) {
  const int64_t v = t.integer(key, fallback);
  if (v < lo || v > hi)
    t.fail(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                    std::to_string(v));
  return static_cast<int>(v);
}

// The scenario's name names its output directory out/<name>/: one plain path component.
std::string why_not_a_plain_name(const std::string& name) {
  if (name.empty()) return "must not be empty (it names the output directory out/<name>/)";
  if (name == "." || name == "..")
    return "\"" + name + "\" is not a name (it names the output directory out/<name>/)";
  for (const char c : name) {
    if (c == '/' || c == '\\')
      return "\"" + name +
             "\" holds a path separator; the name is one directory name inside out/, e.g. "
             "\"elbow_10dps\"";
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return "must not hold control characters (it names the output directory out/<name>/)";
  }
  return "";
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

// The most a node may sit off its site [m]: it is strapped on the segment, whose radius is a few
// centimetres.
constexpr double kMaxMountOffsetM = 0.2;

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
    m.margin_rad = t.quantity("margin", Dimension::kAngle, m.margin_rad);
    if (m.margin_rad < 0) t.fail("margin", "must not be negative");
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

// Node names of a `nodes` key: "upper_arm", "forearm"; absent: both.
sim::world::NodeSet read_nodes(TableReader& t) {
  if (!t.has("nodes")) return sim::world::kAllNodes;
  sim::world::NodeSet out = {false, false};
  for (const auto& name : t.strings("nodes")) {
    if (name == "upper_arm")
      out[static_cast<size_t>(sim::Node::kUpperArm)] = true;
    else if (name == "forearm")
      out[static_cast<size_t>(sim::Node::kForearm)] = true;
    else
      t.fail("nodes", "\"" + name + "\" is not a node; nodes are \"upper_arm\", \"forearm\"");
  }
  if (!out[0] && !out[1]) t.fail("nodes", "must name at least one node");
  return out;
}

// Each table of a key that holds one table ([a.b]) or an array of them ([[a.b]]).
std::vector<TableReader> tables_of(const toml::table& parent, const TableReader& parent_reader,
                                   std::string_view key) {
  std::vector<TableReader> out;
  const toml::node* n = parent.get(key);
  if (!n) return out;
  if (const toml::table* t = n->as_table()) {
    out.emplace_back(*t, parent_reader.file(), parent_reader.dotted(key));
  } else if (const toml::array* a = n->as_array()) {
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const std::string name = parent_reader.dotted(key) + "[" + std::to_string(i) + "]";
      if (!e.is_table()) {
        throw ScenarioError(parent_reader.file(), static_cast<int>(e.source().begin.line),
                            static_cast<int>(e.source().begin.column), name, "expected a table");
      }
      out.emplace_back(*e.as_table(), parent_reader.file(), name);
    }
  } else {
    parent_reader.fail(key, "expected a table or an array of tables");
  }
  return out;
}

// Start and stop of a time-limited disturbance ("stop" absent: the end of the run); it must
// start before the run of `run_s` ends, or it would never act.
void read_start_stop(TableReader& t, double& start_s, double& stop_s, double run_s) {
  start_s = read_time(t, "start", start_s, false);
  if (start_s >= run_s)
    t.fail("start", seconds_text(start_s) + " is not before the run ends at " +
                        seconds_text(run_s) + ": the disturbance would never act");
  if (t.has("stop")) {
    stop_s = read_time(t, "stop", std::nullopt, false);
    if (stop_s < start_s) t.fail("stop", "must not come before start");
  }
}

// A direction key: three plain numbers (normalised on use). Absent: the fallback.
Eigen::Vector3d read_axis(TableReader& t, std::string_view key, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d v = t.vector3(key, Dimension::kDimensionless, fallback);
  if (t.has(key) && v.norm() < 1e-12) t.fail(key, "must not be the zero vector");
  return v;
}

// [disturbances]: what disturbs the truth the chips see (sim/world, docs/world.md).
sim::world::DisturbanceParams read_disturbances(const toml::table& table, TableReader t,
                                                double run_s, double rate_hz) {
  namespace w = sim::world;
  w::DisturbanceParams p;
  for (const auto& key : t.keys()) {
    if (key != "dipole" && key != "attached_magnet" && key != "gradient" && key != "tapping" &&
        key != "vibration") {
      t.fail(key,
             "unknown key; [disturbances] holds dipole, attached_magnet, gradient, tapping, "
             "vibration");
    }
  }
  for (TableReader d : tables_of(table, t, "dipole")) {
    w::StationaryDipole x;
    x.p_W = d.vector3("position", Dimension::kLength);
    x.moment_W = d.vector3("moment", Dimension::kMagneticMoment);
    x.min_distance_m = d.quantity("min_distance", Dimension::kLength, x.min_distance_m);
    if (x.min_distance_m <= 0) d.fail("min_distance", "must be positive");
    x.nodes = read_nodes(d);
    d.finish();
    p.dipoles.push_back(x);
  }
  for (TableReader a : tables_of(table, t, "attached_magnet")) {
    w::AttachedMagnet x;
    x.r_S = a.vector3("position", Dimension::kLength);
    if (x.r_S.norm() < 1e-3)
      a.fail("position", "the magnet must be at least 1 mm from the sensor (r = 0 is inside it)");
    x.moment_S = a.vector3("moment", Dimension::kMagneticMoment);
    const char* rows[3] = {"soft_iron_x", "soft_iron_y", "soft_iron_z"};
    for (int i = 0; i < 3; ++i) {
      x.soft_iron_S.row(i) =
          a.vector3(rows[i], Dimension::kDimensionless, Eigen::Vector3d::Unit(i)).transpose();
    }
    if (!(x.soft_iron_S.determinant() > 0.0))
      a.fail(a.has("soft_iron_x") ? "soft_iron_x" : "",
             "soft iron must have a positive determinant (it cannot flip or flatten the field)");
    x.nodes = read_nodes(a);
    a.finish();
    p.attached_magnets.push_back(x);
  }
  for (TableReader g : tables_of(table, t, "gradient")) {
    w::FieldGradient x;
    x.p0_W = g.vector3("origin", Dimension::kLength, x.p0_W);
    const char* rows[3] = {"gradient_x", "gradient_y", "gradient_z"};
    for (int i = 0; i < 3; ++i) {
      x.G_uT_per_m.row(i) =
          g.vector3(rows[i], Dimension::kMagneticGradient, Eigen::Vector3d::Zero()).transpose();
    }
    // Errors point at a row the file gives: one of the asymmetric pair, or the last for a trace.
    const Eigen::Matrix3d asym = (x.G_uT_per_m - x.G_uT_per_m.transpose()).cwiseAbs();
    Eigen::Index i_max = 0, j_max = 0;
    if (asym.maxCoeff(&i_max, &j_max) > x.tolerance_uT_per_m) {
      int i = static_cast<int>(std::max(i_max, j_max));
      int j = static_cast<int>(std::min(i_max, j_max));
      if (!g.has(rows[i])) std::swap(i, j);
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "the gradient must be symmetric (a curl-free field): dB%c/d%c = %.6g uT/m but "
                    "dB%c/d%c = %.6g uT/m",
                    "xyz"[i], "xyz"[j], x.G_uT_per_m(i, j), "xyz"[j], "xyz"[i], x.G_uT_per_m(j, i));
      g.fail(rows[i], buf);
    }
    if (std::abs(x.G_uT_per_m.trace()) > x.tolerance_uT_per_m) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "the gradient must be traceless (a divergence-free field): dBx/dx + dBy/dy + "
                    "dBz/dz = %.6g uT/m",
                    x.G_uT_per_m.trace());
      g.fail(g.has(rows[2]) ? rows[2] : g.has(rows[1]) ? rows[1] : rows[0], buf);
    }
    x.nodes = read_nodes(g);
    g.finish();
    p.gradients.push_back(x);
  }
  for (TableReader k : tables_of(table, t, "tapping")) {
    w::Tapping x;
    x.rate_hz = k.quantity("rate", Dimension::kFrequency, x.rate_hz);
    if (x.rate_hz <= 0) k.fail("rate", "must be positive");
    x.regular = k.choice("timing", {"poisson", "regular"}, "poisson") == "regular";
    x.peak_accel_mps2 = k.quantity("peak_accel", Dimension::kAcceleration, x.peak_accel_mps2);
    if (x.peak_accel_mps2 < 0) k.fail("peak_accel", "must not be negative");
    x.peak_rate_rad_s = k.quantity("peak_rate", Dimension::kAngularRate, x.peak_rate_rad_s);
    if (x.peak_rate_rad_s < 0) k.fail("peak_rate", "must not be negative");
    x.duration_s = read_time(k, "duration", x.duration_s, true);
    // Taps are added to the truth at its samples: a shorter one falls between them.
    if (x.duration_s * rate_hz < 2) {
      k.fail("duration", seconds_text(x.duration_s) +
                             " is shorter than two truth samples (1 / [truth] rate = " +
                             seconds_text(1 / rate_hz) + "): the tap would be missed");
    }
    if (x.rate_hz * x.duration_s > 1) {
      k.fail("rate", "taps of " + seconds_text(x.duration_s) +
                         " at this rate would overlap into a continuous shake: rate * duration "
                         "must be at most 1 (use [disturbances.vibration])");
    }
    x.amplitude_spread =
        k.quantity("amplitude_spread", Dimension::kDimensionless, x.amplitude_spread);
    if (x.amplitude_spread < 0 || x.amplitude_spread > 1)
      k.fail("amplitude_spread", "must be in [0, 1] (0 % to 100 %)");
    x.accel_axis_S = read_axis(k, "accel_axis", x.accel_axis_S);
    x.rate_axis_S = read_axis(k, "rate_axis", x.rate_axis_S);
    read_start_stop(k, x.start_s, x.stop_s, run_s);
    x.nodes = read_nodes(k);
    k.finish();
    p.tapping.push_back(x);
  }
  for (TableReader v : tables_of(table, t, "vibration")) {
    w::Vibration x;
    x.frequency_hz = v.quantity("frequency", Dimension::kFrequency, x.frequency_hz);
    if (x.frequency_hz <= 0) v.fail("frequency", "must be positive");
    x.accel_amplitude_mps2 =
        v.quantity("accel_amplitude", Dimension::kAcceleration, x.accel_amplitude_mps2);
    if (x.accel_amplitude_mps2 < 0) v.fail("accel_amplitude", "must not be negative");
    x.rate_amplitude_rad_s =
        v.quantity("rate_amplitude", Dimension::kAngularRate, x.rate_amplitude_rad_s);
    if (x.rate_amplitude_rad_s < 0) v.fail("rate_amplitude", "must not be negative");
    for (const auto& h : v.strings("harmonics", std::vector<std::string>{})) {
      std::string why;
      const auto r = parse_quantity(h, Dimension::kDimensionless, &why);
      if (!r) v.fail("harmonics", why);
      if (*r < 0) v.fail("harmonics", "relative amplitudes must not be negative");
      x.harmonics.push_back(*r);
    }
    // The vibration is added to the truth at its samples: its highest harmonic must stay below
    // their Nyquist frequency, or it aliases into a slower, wrong one.
    const double top_hz = x.frequency_hz * static_cast<double>(1 + x.harmonics.size());
    if (top_hz >= 0.5 * rate_hz) {
      char buf[220];
      std::snprintf(buf, sizeof buf,
                    "its highest harmonic (%.6g Hz) must lie below half the truth rate (%.6g Hz "
                    "of [truth] rate): the truth samples it and it would alias",
                    top_hz, 0.5 * rate_hz);
      v.fail(x.harmonics.empty() ? "frequency" : "harmonics", buf);
    }
    x.accel_axis_S = read_axis(v, "accel_axis", x.accel_axis_S);
    x.rate_axis_S = read_axis(v, "rate_axis", x.rate_axis_S);
    x.random_phase = v.boolean("random_phase", x.random_phase);
    read_start_stop(v, x.start_s, x.stop_s, run_s);
    x.nodes = read_nodes(v);
    v.finish();
    p.vibration.push_back(x);
  }
  // The model's own checks, so code-built and file-read params pass the same gate.
  try {
    sim::world::validate(p);
  } catch (const std::invalid_argument& e) {
    t.fail("", e.what());
  }
  return p;
}

// How long a motion holds still from t = 0 [s]: the time the nodes have to calibrate and be donned.
double initial_rest_s(const sim::MotionSpec& motion, std::string* key) {
  struct V {
    std::string* key;
    double operator()(const sim::Rest& r) const {
      *key = "motion.duration";
      return r.duration_s;
    }
    double operator()(const sim::Hold& h) const {
      *key = "motion.duration";
      return h.duration_s;
    }
    double operator()(const sim::ElbowRamp& e) const {
      *key = "motion.hold_before";
      return e.hold_before_s;
    }
    double operator()(const sim::SmoothRandom& r) const {
      *key = "motion.lead_in";
      return r.lead_in_s;
    }
    double operator()(const sim::RigSwing& r) const {
      *key = "motion.lead_in + motion.dwell";
      return r.lead_in_s + r.dwell_s;
    }
  };
  return std::visit(V{key}, motion);
}

// [wear]: the nodes strapped on the arm (sim/world/wear.hpp, docs/world.md "Worn nodes").
sim::world::WearParams read_wear(const toml::table& table, TableReader t,
                                 const sim::MotionSpec& motion, double run_s) {
  namespace w = sim::world;
  w::WearParams p;
  // Checked by hand: `slip` is an array of tables, which the reader's finish() cannot mark read.
  static const char* const kKeys[] = {
      "misalignment_std", "tissue",   "tissue_frequency", "tissue_damping", "tissue_rotation",
      "tissue_translation", "slip_rate", "slip", "calibration", "table_time", "don_time", "nodes"};
  for (const auto& key : t.keys()) {
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      t.fail(key,
             "unknown key; [wear] holds misalignment_std, tissue, tissue_frequency, "
             "tissue_damping, tissue_rotation, tissue_translation, slip_rate, slip, calibration, "
             "table_time, don_time, nodes");
    }
  }
  auto non_negative = [&](std::string_view key, double v) {
    if (!std::isfinite(v) || v < 0) t.fail(key, "must be finite and not negative");
    return v;
  };
  auto positive = [&](std::string_view key, double v) {
    if (!std::isfinite(v) || v <= 0) t.fail(key, "must be positive");
    return v;
  };
  p.misalignment_std_rad = non_negative(
      "misalignment_std", t.quantity("misalignment_std", Dimension::kAngle, p.misalignment_std_rad));
  if (p.misalignment_std_rad > std::numbers::pi)
    t.fail("misalignment_std", "must be at most 180 deg (a spread of mounting angles)");
  p.tissue.enabled = t.boolean("tissue", p.tissue.enabled);
  p.tissue.frequency_hz = positive(
      "tissue_frequency", t.quantity("tissue_frequency", Dimension::kFrequency, p.tissue.frequency_hz));
  p.tissue.damping_ratio = non_negative(
      "tissue_damping",
      t.quantity("tissue_damping", Dimension::kDimensionless, p.tissue.damping_ratio));
  p.tissue.rotation = t.boolean("tissue_rotation", p.tissue.rotation);
  p.tissue.translation = t.boolean("tissue_translation", p.tissue.translation);
  p.slip_rate_rad_s = t.quantity("slip_rate", Dimension::kAngularRate, p.slip_rate_rad_s);
  if (!std::isfinite(p.slip_rate_rad_s)) t.fail("slip_rate", "must be finite");
  if (std::abs(p.slip_rate_rad_s) > kMaxSlipRateRadS)
    t.fail("slip_rate",
           "must be within +-10 deg/s: a strap creeps; faster is a loose node "
           "(give it as [[wear.slip]])");
  for (TableReader s : tables_of(table, t, "slip")) {
    w::StrapSlip x;
    x.t_s = s.quantity("at", Dimension::kTime);
    if (!std::isfinite(x.t_s) || x.t_s < 0) s.fail("at", "must be finite and not negative");
    if (x.t_s >= run_s)
      s.fail("at", seconds_text(x.t_s) + " is not before the run ends at " + seconds_text(run_s) +
                       ": the slip would never happen");
    x.angle_rad = s.quantity("angle", Dimension::kAngle);
    if (!std::isfinite(x.angle_rad)) s.fail("angle", "must be finite");
    x.duration_s = read_time(s, "duration", x.duration_s, true);
    s.finish();
    p.slips.push_back(x);
  }
  const std::string cal = t.choice("calibration", {"table", "in_place"}, "table");
  p.calibration = cal == "table" ? w::CalibrationPose::kTable : w::CalibrationPose::kInPlace;
  p.table_time_s =
      positive("table_time", t.quantity("table_time", Dimension::kTime, p.table_time_s));
  p.don_time_s = positive("don_time", t.quantity("don_time", Dimension::kTime, p.don_time_s));
  p.nodes = read_nodes(t);
  if (p.calibration == w::CalibrationPose::kTable) {
    // The subject holds the start pose while the nodes lie on the table and are strapped on.
    std::string rest_key;
    const double rest = initial_rest_s(motion, &rest_key);
    if (p.worn_from_s() > rest + 1e-9) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "calibration on the table needs the arm still for table_time + don_time = "
                    "%.6g s, but the motion holds still for %.6g s (%s); lengthen %s or shorten "
                    "table_time / don_time",
                    p.worn_from_s(), rest, rest_key.c_str(), rest_key.c_str());
      t.fail(t.has("don_time") ? "don_time" : t.has("table_time") ? "table_time" : "calibration",
             buf);
    }
  }
  if (const std::string why = w::why_invalid(p); !why.empty()) t.fail("", why);
  return p;
}

Scenario read(toml::table root_table, const std::string& path) {
  Scenario sc;
  sc.path = path;
  // Moved, not copied: a copied toml++ node drops its source position, and the later stages'
  // errors name the line of a key in sc.source.
  sc.source = std::move(root_table);
  TableReader root(sc.source, path, "");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();

  auto meta = root.sub("scenario");
  if (!meta) root.fail("", "missing the [scenario] table");
  sc.name = meta->string("name", std::filesystem::path(path).stem().string());
  if (const std::string why = why_not_a_plain_name(sc.name); !why.empty())
    meta->fail(meta->has("name") ? "name" : "",
               meta->has("name") ? why : "the file's stem as name: " + why);
  sc.description = meta->string("description", "");
  const int64_t seed = meta->integer("seed", 1);
  if (seed < 0) meta->fail("seed", "must not be negative");
  sc.seed = static_cast<uint64_t>(seed);
  const double duration = read_time(*meta, "duration", 0.0, false);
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
  // The truth generator's rules (sim/truth/truth_generator.cpp), checked here to name the key.
  tc.rate_hz = truth->quantity("rate", Dimension::kFrequency, tc.rate_hz);
  if (!(tc.rate_hz > 0)) truth->fail("rate", "must be positive");
  const double period_ns = 1e9 / tc.rate_hz;
  if (!(period_ns >= 1) || std::abs(period_ns - std::round(period_ns)) > 1e-6)
    truth->fail("rate",
                "the output period 1 / rate must be a whole number of nanoseconds "
                "(e.g. \"1000 Hz\", \"500 Hz\", \"2000 Hz\")");
  const double period_s = std::round(period_ns) * 1e-9;
  tc.physics_dt_s = truth->quantity("physics_dt", Dimension::kTime, tc.physics_dt_s);
  if (truth->has("physics_dt") && !(tc.physics_dt_s > 0))
    truth->fail("physics_dt", "must be positive (leave it out for the scene's default)");
  const double dt_s = tc.physics_dt_s > 0                ? tc.physics_dt_s
                      : tc.scene == sim::SceneKind::kRig ? 1e-4
                                                         : 0.25e-3;
  const double substeps = std::round(period_s / dt_s);
  if (substeps < 1 || std::abs(substeps * dt_s - period_s) > 1e-9 * period_s) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the physics step %.6g ms must divide the output period 1 / rate = %.6g ms "
                  "into a whole number of steps",
                  dt_s * 1e3, period_s * 1e3);
    truth->fail(truth->has("physics_dt") ? "physics_dt" : "rate", buf);
  }
  tc.m_W_uT = truth->vector3("field_W", Dimension::kMagneticField, tc.m_W_uT);
  if (tc.m_W_uT.norm() > kMaxFieldUT) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "|field_W| = %.6g uT is no Earth field: at most %.6g uT (the Earth's is 25 to "
                  "65 uT; the AK8975 saturates at 1229 uT)",
                  tc.m_W_uT.norm(), kMaxFieldUT);
    truth->fail("field_W", buf);
  }
  tc.scene_options.magnetic_W_uT = tc.m_W_uT;
  tc.control_bandwidth_hz =
      truth->quantity("control_bandwidth", Dimension::kFrequency, tc.control_bandwidth_hz);
  if (!(tc.control_bandwidth_hz > 0)) truth->fail("control_bandwidth", "must be positive");
  if (tc.control_bandwidth_hz * dt_s > kMaxBandwidthTimesStep) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%.6g Hz is too fast for the physics step of %.6g ms: at most 1 / (50 "
                  "physics_dt) = %.6g Hz, or the tracking controller is not stable",
                  tc.control_bandwidth_hz, dt_s * 1e3, kMaxBandwidthTimesStep / dt_s);
    truth->fail("control_bandwidth", buf);
  }
  std::optional<models::ArmModel> arm;
  if (tc.scene == sim::SceneKind::kArm) {
    try {
      arm = models::load_arm_urdf(tc.arm_urdf_path);
    } catch (const models::ModelError& e) {
      truth->fail("urdf", e.what());
    }
  }
  if (auto mounts = truth->sub("mount")) {
    // Segment lengths: proximal to distal joint, as models/scene.cpp places the node sites.
    auto segment_m = [&](std::string_view distal) {
      return arm->find_joint(distal)->X_PJ.translation().norm();
    };
    const double upper_m = arm ? segment_m("elbow_flexion") : 0.0;
    const double fore_m = arm ? segment_m(models::kWristJoint) : 0.0;
    if (auto m = mounts->sub("upper_arm"))
      tc.scene_options.upper_arm =
          read_mount(*m, tc.scene_options.upper_arm, arm ? &upper_m : nullptr, tc.arm_urdf_path);
    if (auto m = mounts->sub("forearm"))
      tc.scene_options.forearm =
          read_mount(*m, tc.scene_options.forearm, arm ? &fore_m : nullptr, tc.arm_urdf_path);
    mounts->finish();
  }
  if (auto rig = truth->sub("rig")) {
    if (tc.scene != sim::SceneKind::kRig) rig->fail("", "[truth.rig] given but scene is \"arm\"");
    tc.rig = read_rig(*rig, tc.rig);
  }
  truth->finish();

  auto motion = root.sub("motion");
  if (!motion) root.fail("", "missing the [motion] table");
  tc.motion = read_motion(*motion, tc.scene, arm ? &*arm : nullptr, sc.seed);
  try {
    sim::validate_motion(tc.motion, arm ? &*arm : nullptr,
                         tc.scene == sim::SceneKind::kRig ? &tc.rig : nullptr);
  } catch (const std::invalid_argument& e) {
    motion->fail("", e.what());
  }
  const double run_s = run_duration_s(sc);
  if (!(run_s <= kMaxRunDurationS)) {
    // Each time of the motion is within a day, so its sum or a slow rate made it this long.
    motion->fail("", "the motion lasts " + seconds_text(run_s) +
                         ", longer than a run may last (at most " + seconds_text(kMaxRunDurationS) +
                         ", one day); shorten it or give [scenario] duration");
  }
  if (std::llround(run_s * tc.rate_hz) < 1) {
    meta->fail(meta->has("duration") ? "duration" : "", "the run (" + seconds_text(run_s) +
                                                            ") is shorter than one truth sample (" +
                                                            seconds_text(period_s) + ")");
  }
  if (auto wear = root.sub("wear"))
    sc.wear = read_wear(*sc.source["wear"].as_table(), *wear, tc.motion, run_s);
  if (auto d = root.sub("disturbances"))
    sc.disturbances =
        read_disturbances(*sc.source["disturbances"].as_table(), *d, run_s, tc.rate_hz);
  // The stages after the truth (sensors, fusion, clocks, scoring, faults) read their own tables;
  // until then they are accepted here and checked by their loaders.
  for (const char* later : {"sensors", "fusion", "clocks", "scoring"}) (void)root.sub(later);
  root.accept("faults");  // [[faults]]: experiments/runner/faults_config.hpp
  root.finish();
  return sc;
}

}  // namespace

double run_duration_s(const Scenario& sc) {
  const auto& tc = sc.truth;
  return tc.duration_s > 0 ? tc.duration_s
                           : sim::motion_duration_s(
                                 tc.motion, tc.scene == sim::SceneKind::kRig ? &tc.rig : nullptr);
}

Scenario parse_scenario(std::string_view toml_text, const std::string& path) {
  toml::table t;
  try {
    t = toml::parse(toml_text, std::string_view(path));
  } catch (const toml::parse_error& e) {
    throw ScenarioError(path, static_cast<int>(e.source().begin.line),
                        static_cast<int>(e.source().begin.column), "",
                        std::string(e.description()));
  }
  return read(std::move(t), path);
}

Scenario load_scenario(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ScenarioError(path, 0, 0, "", "no such scenario file");
  return read(parse_toml_file(path), path);
}

}  // namespace armtwin::experiments
