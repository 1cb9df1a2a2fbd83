// The stepper rig: the swing reaches its target within a microstep, and the steps ring as the
// stepper's torque law and the platform's inertia predict.
#include "sim/truth/truth_generator.hpp"

#include <gtest/gtest.h>

#include <complex>
#include <numbers>

namespace armtwin::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

std::vector<TruthSample> run(TruthGenerator& g, std::vector<double>* cmd = nullptr) {
  std::vector<TruthSample> out;
  TruthSample s;
  while (g.next(s)) {
    out.push_back(s);
    if (cmd) cmd->push_back(g.rig_command_rad());
  }
  return out;
}

TruthConfig rig_config(models::RigAxis axis, RigSwing swing) {
  TruthConfig c;
  c.scene = SceneKind::kRig;
  c.rig.axis = axis;
  c.motion = swing;
  return c;
}

// A lead-in delays the first move by exactly its length and adds it to the run.
TEST(Rig, GivenLeadInWhenRunThenCommandStillUntilLeadInPlusDwell) {
  RigSwing sw;
  sw.cycles = 1;
  sw.dwell_s = 0.5;
  sw.lead_in_s = 1.5;
  TruthGenerator g(rig_config(models::RigAxis::kY, sw));
  const double T_move = 0.8675;  // as worked out below
  EXPECT_EQ(g.total_samples(), std::llround((1.5 + 0.5 + 2 * (T_move + 0.5)) * 1000));
  std::vector<double> cmd;
  const auto v = run(g, &cmd);
  for (size_t k = 0; k < 2000; ++k) {
    ASSERT_EQ(cmd[k], 0.0) << k;
    for (const auto& n : v[k].node) ASSERT_LT(n.omega_S.norm(), 1e-9) << k;
  }
  EXPECT_GT(cmd[2100], 0.0);
}

TEST(Rig, GivenThirtyDegreeSwingWhenRunThenTargetReachedWithinOneMicrostepAndBackToZero) {
  RigSwing sw;  // 30 deg, 400 microsteps/s, 2000 microsteps/s^2, 1/16 microstepping
  sw.cycles = 1;
  sw.dwell_s = 0.5;
  TruthGenerator g(rig_config(models::RigAxis::kZ, sw));
  // By hand: 30 / (1.8 / 16) = 266.67 -> 267 microsteps; ramps of 400/2000 = 0.2 s cover 40
  // microsteps each, cruise (267 - 80) / 400 = 0.4675 s: one move lasts 0.8675 s.
  const double micro = 1.8 / 16 * kDeg, T_move = 0.8675;
  EXPECT_EQ(g.total_samples(), std::llround((0.5 + 2 * (T_move + 0.5)) * 1000));
  std::vector<double> cmd;
  const auto v = run(g, &cmd);
  const size_t k_top = static_cast<size_t>((0.5 + T_move + 0.45) * 1000);  // end of top dwell
  EXPECT_NEAR(cmd[k_top], 267 * micro, 1e-12);
  EXPECT_LE(std::abs(cmd[k_top] - 30 * kDeg), micro / 2);
  EXPECT_LE(std::abs(v[k_top].q_joint[0] - 30 * kDeg), micro);
  EXPECT_LE(std::abs(v.back().q_joint[0]), micro);
  EXPECT_NEAR(cmd.back(), 0.0, 1e-12);
  // The nodes turn with the platform about W's z: their yaw is the platform angle.
  for (const auto& n : v[k_top].node) EXPECT_NEAR(n.rpy.z(), v[k_top].q_joint[0], 1e-9);
  // The command is a staircase of whole microsteps that moves during the move only.
  for (size_t k = 0; k < cmd.size(); ++k) {
    const double steps = cmd[k] / micro;
    EXPECT_NEAR(steps, std::round(steps), 1e-9);
    if (k < 500) {
      EXPECT_EQ(cmd[k], 0.0);
    }
  }
}

TEST(Rig, GivenEachAxisWhenSwungThenTheMatchingEulerAngleFollowsThePlatform) {
  RigSwing sw;
  sw.amplitude_rad = 20 * kDeg;
  sw.cycles = 1;
  sw.dwell_s = 0.3;
  sw.max_step_rate_hz = 800;
  sw.accel_steps_s2 = 8000;
  for (int axis = 0; axis < 3; ++axis) {
    TruthGenerator g(rig_config(static_cast<models::RigAxis>(axis), sw));
    const auto v = run(g);
    // Largest excursion of the platform and of each Euler angle of the upper-arm node.
    double q_max = 0;
    Eigen::Vector3d rpy_max = Eigen::Vector3d::Zero();
    for (const auto& s : v) {
      q_max = std::max(q_max, s.q_joint[0]);
      rpy_max = rpy_max.cwiseMax(s.node[0].rpy.cwiseAbs());
    }
    EXPECT_NEAR(q_max, 20 * kDeg, 0.2 * kDeg) << axis;  // within the ringing's overshoot
    for (int e = 0; e < 3; ++e) {
      if (e == axis) {
        EXPECT_NEAR(rpy_max(e), q_max, 1e-9) << axis;
      } else {
        EXPECT_LT(rpy_max(e), 1e-9) << axis;
      }
    }
  }
}

// Amplitude of the component of x at frequency f (sampled at fs) over a window holding a whole
// number of its periods (Goertzel / single-bin DFT, mean removed).
double line_amplitude(const std::vector<double>& x, double f, double fs) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= x.size();
  std::complex<double> acc = 0;
  for (size_t n = 0; n < x.size(); ++n)
    acc += (x[n] - mean) * std::polar(1.0, -2 * kPi * f * n / fs);
  return 2.0 * std::abs(acc) / x.size();
}

struct LineResult {
  double at_step_rate, neighbour, predicted;
};

// Runs one swing about W's x at a constant 300 microsteps/s cruise and measures the line at the
// step rate in the truth angular rate about the axis.
LineResult measure_line(double holding_torque_Nm) {
  RigSwing sw;
  sw.cycles = 1;
  sw.dwell_s = 0.3;
  sw.max_step_rate_hz = 300.0;  // harmonics alias away from 300 Hz at 1 kHz (9th is the first back)
  TruthConfig c = rig_config(models::RigAxis::kX, sw);
  c.rig.stepper.holding_torque_Nm = holding_torque_Nm;
  TruthGenerator g(c);
  const auto v = run(g);
  // Cruise: after the 0.15 s ramp (plus 0.1 s for the ramp's ringing to fade) until before the
  // deceleration; 520 samples = 156 periods of 300 Hz.
  const size_t k0 = static_cast<size_t>((0.3 + 0.15 + 0.1) * 1000);
  std::vector<double> w;
  for (size_t k = k0; k < k0 + 520; ++k) w.push_back(v[k].node[0].omega_S.x());
  LineResult r;
  r.at_step_rate = line_amplitude(w, 300.0, 1000.0);
  r.neighbour = std::max(line_amplitude(w, 263.0, 1000.0), line_amplitude(w, 337.0, 1000.0));
  // Linear model: the commanded staircase is the ramp minus a sawtooth of one microstep delta,
  // whose fundamental has amplitude delta/pi. The shaft follows through
  // H = k / (k - J w^2 + i c w), k = T_hold * N_r, J = platform + rotor; rate = w * angle.
  const auto& sp = c.rig.stepper;
  const double k = sp.holding_torque_Nm * sp.rotor_teeth;
  const double J = c.rig.axis_inertia_kgm2() + sp.rotor_inertia_kgm2;
  const double ws = 2 * kPi * 300.0;
  const std::complex<double> H = k / std::complex<double>(k - J * ws * ws, sp.damping_Nms * ws);
  r.predicted = ws * sp.microstep_rad() / kPi * std::abs(H);
  return r;
}

TEST(Rig, GivenConstantStepRateWhenRunThenStepRingingIsASpectralLineOfPredictedSize) {
  const LineResult r = measure_line(0.40);
  std::printf("line at 300 Hz: %.4g rad/s (predicted %.4g), neighbours %.3g\n", r.at_step_rate,
              r.predicted, r.neighbour);
  EXPECT_NEAR(r.at_step_rate, r.predicted, 0.10 * r.predicted);
  EXPECT_LT(r.neighbour, 0.1 * r.at_step_rate);
}

TEST(Rig, GivenStifferMotorWhenRunThenStepLineGrowsAsThePhysicsPredicts) {
  const LineResult soft = measure_line(0.20), stiff = measure_line(0.80);
  const double measured = stiff.at_step_rate / soft.at_step_rate;
  const double predicted = stiff.predicted / soft.predicted;  // ~4: far above resonance |H| ~ k
  std::printf("stiff/soft line ratio %.4g (predicted %.4g)\n", measured, predicted);
  EXPECT_GT(predicted, 3.5);
  EXPECT_NEAR(measured, predicted, 0.10 * predicted);
}

TEST(Rig, GivenRestWhenRunThenNodesAreStillAndReadGravityUp) {
  TruthConfig c;
  c.scene = SceneKind::kRig;
  c.rig.axis = models::RigAxis::kY;
  c.motion = Rest{0.2, {}};
  TruthGenerator g(c);
  const auto v = run(g);
  ASSERT_EQ(v.size(), 200u);
  for (const auto& s : v)
    for (const auto& n : s.node) {
      EXPECT_LT(n.omega_S.norm(), 1e-12);
      EXPECT_LT((n.f_S - Eigen::Vector3d(0, 0, 9.80665)).norm(), 1e-9);
    }
}

TEST(Rig, GivenArmMotionOnRigWhenConstructedThenErrorSaysItNeedsTheArm) {
  TruthConfig c;
  c.scene = SceneKind::kRig;
  c.motion = Hold{{{"elbow_flexion", 0.5}}, 1.0};
  try {
    TruthGenerator g(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("arm"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armtwin::sim
