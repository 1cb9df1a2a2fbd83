#include "sim/truth/motion.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace armtwin::sim {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string deg(double rad) {
  std::ostringstream s;
  s.precision(6);
  s << rad * kDeg;
  return s.str();
}

[[noreturn]] void bad(const std::string& what) {
  throw std::invalid_argument(what);
}

void positive(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v)) bad(field + " must be positive and finite");
}

const models::JointSpec& joint_or_throw(const models::ArmModel& arm, const std::string& name,
                                        const std::string& field) {
  const int i = arm.joint_index(name);
  if (i < 0) {
    std::string known;
    for (const auto& j : arm.joints) known += (known.empty() ? "" : ", ") + j.name;
    bad(field + ": unknown joint '" + name + "' (known: " + known + ")");
  }
  return arm.joints[i];
}

void check_angle(const models::ArmModel& arm, const std::string& name, double q,
                 const std::string& field) {
  const auto& j = joint_or_throw(arm, name, field);
  if (!std::isfinite(q)) bad(field + ": joint '" + name + "' angle is not finite");
  if (q < j.lower_rad - 1e-9 || q > j.upper_rad + 1e-9)  // 1e-9 rad: rounding in the URDF
    bad(field + ": joint '" + name + "' = " + deg(q) + " deg is outside its limits [" +
        deg(j.lower_rad) + ", " + deg(j.upper_rad) + "] deg (" + arm.source_path + ")");
}

void check_pose(const models::ArmModel& arm, const JointAngles& pose, const std::string& field) {
  for (const auto& [name, q] : pose) check_angle(arm, name, q, field);
}

const models::ArmModel& need_arm(const models::ArmModel* arm, const char* kind) {
  if (!arm) bad(std::string("motion '") + kind + "' needs the arm scene, not the rig");
  return *arm;
}

}  // namespace

double TrapezoidMove::duration_s() const {
  if (steps <= 0.0) return 0.0;
  const double n_ramp = v_max * v_max / accel;  // both ramps
  if (steps >= n_ramp) return 2.0 * v_max / accel + (steps - n_ramp) / v_max;
  return 2.0 * std::sqrt(steps / accel);
}

double TrapezoidMove::position(double t) const {
  if (steps <= 0.0 || t <= 0.0) return 0.0;
  const double T = duration_s();
  if (t >= T) return steps;
  const double n_ramp = v_max * v_max / accel;
  const double t_acc = steps >= n_ramp ? v_max / accel : std::sqrt(steps / accel);
  const double v_peak = accel * t_acc;
  if (t < t_acc) return 0.5 * accel * t * t;
  if (t > T - t_acc) {
    const double r = T - t;
    return steps - 0.5 * accel * r * r;
  }
  return 0.5 * accel * t_acc * t_acc + v_peak * (t - t_acc);
}

double motion_duration_s(const MotionSpec& motion, const models::RigParams* rig) {
  struct V {
    models::StepperParams p;
    double operator()(const Rest& r) const { return r.duration_s; }
    double operator()(const Hold& h) const { return h.duration_s; }
    double operator()(const ElbowRamp& e) const {
      const double d = std::abs(e.to_rad - e.from_rad);
      const double blend = std::min(e.blend_s, d / e.rate_rad_s);
      return e.hold_before_s + (d > 0.0 ? d / e.rate_rad_s + blend : 0.0) + e.hold_after_s;
    }
    double operator()(const SmoothRandom& s) const { return s.duration_s; }
    double operator()(const RigSwing& r) const {
      const double n = std::round(r.amplitude_rad / p.microstep_rad());
      TrapezoidMove m{n, r.max_step_rate_hz, r.accel_steps_s2};
      return r.lead_in_s + r.dwell_s + r.cycles * 2.0 * (m.duration_s() + r.dwell_s);
    }
  };
  return std::visit(V{rig ? rig->stepper : models::StepperParams{}}, motion);
}

void validate_motion(const MotionSpec& motion, const models::ArmModel* arm,
                     const models::RigParams* rig) {
  if (const auto* r = std::get_if<Rest>(&motion)) {
    positive(r->duration_s, "motion.rest.duration");
    if (!r->pose.empty()) check_pose(need_arm(arm, "rest"), r->pose, "motion.rest.pose");
  } else if (const auto* h = std::get_if<Hold>(&motion)) {
    positive(h->duration_s, "motion.hold.duration");
    check_pose(need_arm(arm, "hold"), h->q_rad, "motion.hold");
  } else if (const auto* e = std::get_if<ElbowRamp>(&motion)) {
    const auto& a = need_arm(arm, "elbow_ramp");
    positive(e->rate_rad_s, "motion.elbow_ramp.rate");
    positive(e->blend_s, "motion.elbow_ramp.blend");
    if (e->hold_before_s < 0 || e->hold_after_s < 0)
      bad("motion.elbow_ramp.hold_before/hold_after must not be negative");
    check_angle(a, "elbow_flexion", e->from_rad, "motion.elbow_ramp.from");
    check_angle(a, "elbow_flexion", e->to_rad, "motion.elbow_ramp.to");
    check_pose(a, e->base_pose, "motion.elbow_ramp.base_pose");
  } else if (const auto* s = std::get_if<SmoothRandom>(&motion)) {
    const auto& a = need_arm(arm, "smooth_random");
    positive(s->duration_s, "motion.smooth_random.duration");
    positive(s->bandwidth_hz, "motion.smooth_random.bandwidth");
    positive(s->max_rate_rad_s, "motion.smooth_random.max_rate");
    if (s->bandwidth_hz < 0.1) bad("motion.smooth_random.bandwidth must be at least 0.1 Hz");
    if (s->components < 1 || s->components > 32)
      bad("motion.smooth_random.components must be in 1..32");
    if (s->margin_rad < 0) bad("motion.smooth_random.margin must not be negative");
    for (const auto& j : a.joints)
      if (j.upper_rad - j.lower_rad <= 2.0 * s->margin_rad)
        bad("motion.smooth_random.margin: joint '" + j.name + "' range [" + deg(j.lower_rad) +
            ", " + deg(j.upper_rad) + "] deg is narrower than twice the margin");
    check_pose(a, s->fixed, "motion.smooth_random.fixed");
    if (s->lead_in_s < 0) bad("motion.smooth_random.lead_in must not be negative");
    if (s->lead_in_s > 0) positive(s->fade_in_s, "motion.smooth_random.fade_in");
    if (s->lead_in_s >= s->duration_s)
      bad("motion.smooth_random.lead_in must be shorter than the duration");
  } else if (const auto* g = std::get_if<RigSwing>(&motion)) {
    if (!rig) bad("motion 'rig_swing' needs the rig scene, not the arm");
    positive(g->amplitude_rad, "motion.rig_swing.amplitude");
    if (g->amplitude_rad > std::numbers::pi)
      bad("motion.rig_swing.amplitude = " + deg(g->amplitude_rad) + " deg exceeds 180 deg");
    if (g->cycles < 1) bad("motion.rig_swing.cycles must be at least 1");
    if (g->dwell_s < 0) bad("motion.rig_swing.dwell must not be negative");
    if (g->lead_in_s < 0) bad("motion.rig_swing.lead_in must not be negative");
    positive(g->max_step_rate_hz, "motion.rig_swing.max_step_rate");
    positive(g->accel_steps_s2, "motion.rig_swing.accel");
    if (std::round(g->amplitude_rad / rig->stepper.microstep_rad()) < 1)
      bad("motion.rig_swing.amplitude is smaller than one microstep");
  }
}

}  // namespace armtwin::sim
