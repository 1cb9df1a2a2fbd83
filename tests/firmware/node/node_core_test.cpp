// NodeCore with each selectable filter (NodeParams::algorithm): its output must be exactly what
// the fusion class gives when run directly on the node's calibrated samples, with parameters built
// here from the defaults (6-axis when the magnetometer failed at power-up), and its level start
// must find the node's true inclination.
#include "firmware/node/node_core.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "firmware/ports/host/simulated_system.hpp"
#include "firmware/ports/host/synthetic_truth.hpp"
#include "fusion/madgwick.hpp"
#include "fusion/mahony.hpp"
#include "fusion/mahony_ekf.hpp"
#include "fusion/vqf.hpp"

namespace armtwin::firmware::node {
namespace {

using V = fusion::Vec3<float>;
constexpr double kDeg = M_PI / 180.0;
constexpr FusionAlgorithm kAll[] = {FusionAlgorithm::kMahonyEkf, FusionAlgorithm::kMahony,
                                    FusionAlgorithm::kMadgwick, FusionAlgorithm::kVqf};

// What the node must output for one update: before, after and the before quaternion.
struct Expected {
  fusion::EulerAngles<float> before, after;
  fusion::Quat<float> q_WS;
};

// One filter run directly, started from the node's state right after its level start.
class DirectFilter {
 public:
  DirectFilter(FusionAlgorithm a, bool use_mag, const NodeCore& core, const NodeParams& defaults)
      : a_(a) {
    const float dt = 0.001f;
    auto ekf = defaults.fusion;
    auto madgwick = defaults.madgwick;
    auto vqf = defaults.vqf;
    ekf.mahony.use_magnetometer = use_mag;
    madgwick.use_magnetometer = use_mag;
    vqf.use_magnetometer = use_mag;
    // The AK8975 driver's cycle: a measurement started on one tick is read 9 ms later, the next
    // one starts on the following tick, so one sample per 10 ms.
    const float mag_dt = 10000.0f * 1e-6f;
    ekf_.setup(ekf, dt);
    ekf_.setState(core.fusion().getState());
    mahony_.setup(ekf.mahony, dt);
    mahony_.setState(core.mahony().getState());
    madgwick_.setup(madgwick, dt);
    madgwick_.setState(core.madgwick().getState());
    vqf_.setup(vqf, dt, mag_dt);
    vqf_.setState(core.vqf().getState());
  }

  Expected update(const NodeSample& s) {
    const V w(s.omega_S[0], s.omega_S[1], s.omega_S[2]);
    const V f(s.f_S[0], s.f_S[1], s.f_S[2]);
    const V m(s.m_S[0], s.m_S[1], s.m_S[2]);
    switch (a_) {
      case FusionAlgorithm::kMahonyEkf:
        ekf_.update(w, f, m, 0.001f, s.m_fresh);
        return {ekf_.eulerBefore(), ekf_.eulerAfter(), ekf_.quatBefore_WS()};
      case FusionAlgorithm::kMahony:
        mahony_.update(w, f, m, 0.001f, s.m_fresh);
        return {mahony_.euler(), mahony_.euler(), mahony_.quat_WS()};
      case FusionAlgorithm::kMadgwick:
        madgwick_.update(w, f, m, 0.001f, s.m_fresh);
        return {madgwick_.euler(), madgwick_.euler(), madgwick_.quat_WS()};
      case FusionAlgorithm::kVqf:
        vqf_.update(w, f, m, 0.001f, s.m_fresh);
        return {vqf_.euler(), vqf_.euler(), vqf_.quat_WS()};
    }
    return {};
  }

 private:
  FusionAlgorithm a_;
  fusion::MahonyEkf<float> ekf_;
  fusion::Mahony<float> mahony_;
  fusion::Madgwick<float> madgwick_;
  fusion::Vqf<float> vqf_;
};

// The node's current attitude estimate (the before quaternion) as Eigen.
Eigen::Quaterniond estimate(const NodeOutput& o) {
  return Eigen::Quaterniond(o.q_before_WS[0], o.q_before_WS[1], o.q_before_WS[2], o.q_before_WS[3]);
}

// Angle between the estimated and true up-vector in S [rad].
double tilt_error_rad(const NodeOutput& o, const Eigen::Quaterniond& q_true_WS) {
  const Eigen::Vector3d up_est = estimate(o).normalized().conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = q_true_WS.conjugate() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0));
}

struct RunCheck {
  int updates = 0;            // updates compared
  int mismatches = 0;         // updates whose output differs from the direct run in any bit
  int mag_used = 0;           // updates flagged mag_used
  double start_tilt_rad = 0;  // tilt error right after the level start
  double worst_tilt_rad = 0;  // largest tilt error over the run
};

// Runs the two-node system 4 s (the forearm swings in pitch after 1.5 s) with `algorithm`; the
// master's magnetometer answers with a wrong id if mag_fails. Compares node `n` with its direct
// run.
RunCheck run_node(FusionAlgorithm algorithm, bool mag_fails, sim::Node n,
                  const NodeParams& firmware = NodeParams{}) {
  host::SimulatedSystemParams p;
  p.seed = 77;
  for (auto& nd : p.node) {
    nd.firmware = firmware;
    nd.firmware.algorithm = algorithm;
  }
  if (mag_fails) p.node[0].mag.wia = 0x00;
  host::SimulatedSystem sys(p);
  host::SyntheticNodeMotion up, fore;
  up.q_WS0 = Eigen::Quaterniond(Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitX()));
  fore.axis_W = Eigen::Vector3d(0, 1, 0);
  fore.amplitude_rad = 30 * kDeg;
  fore.t_start_s = 1.5;
  const bool use_mag = !(mag_fails && n == sim::Node::kUpperArm);
  std::optional<DirectFilter> direct;
  RunCheck r;
  for (int64_t k = 0; k < 4000; ++k) {
    const auto s = host::synthetic_sample(up, fore, k);
    sys.step(s);
    const NodeCore& core = sys.core(n);
    if (core.phase() != NodePhase::kRunning) continue;
    const auto& q_true = s.node[static_cast<size_t>(n)].q_WS;
    if (!direct) {
      // The tick calibration ends on: the level start, no update yet.
      EXPECT_FALSE(core.output().updated);
      direct.emplace(algorithm, use_mag, core, firmware);
      const auto q = algorithm == FusionAlgorithm::kMahonyEkf  ? core.fusion().quatBefore_WS()
                     : algorithm == FusionAlgorithm::kMahony   ? core.mahony().quat_WS()
                     : algorithm == FusionAlgorithm::kMadgwick ? core.madgwick().quat_WS()
                                                               : core.vqf().quat_WS();
      NodeOutput start;
      start.q_before_WS[0] = q.w;
      start.q_before_WS[1] = q.x;
      start.q_before_WS[2] = q.y;
      start.q_before_WS[3] = q.z;
      r.start_tilt_rad = tilt_error_rad(start, q_true);
      continue;
    }
    const NodeOutput& o = core.output();
    if (!o.updated) continue;
    EXPECT_EQ(o.algorithm, algorithm);
    const Expected e = direct->update(core.last_sample());
    ++r.updates;
    const bool same = o.rpy_before[0] == e.before.roll_rad &&
                      o.rpy_before[1] == e.before.pitch_rad &&
                      o.rpy_before[2] == e.before.yaw_rad && o.rpy_after[0] == e.after.roll_rad &&
                      o.rpy_after[1] == e.after.pitch_rad && o.rpy_after[2] == e.after.yaw_rad &&
                      o.q_before_WS[0] == e.q_WS.w && o.q_before_WS[1] == e.q_WS.x &&
                      o.q_before_WS[2] == e.q_WS.y && o.q_before_WS[3] == e.q_WS.z;
    if (!same) ++r.mismatches;
    if (o.mag_used) ++r.mag_used;
    r.worst_tilt_rad = std::max(r.worst_tilt_rad, tilt_error_rad(o, q_true));
  }
  return r;
}

class NodeCoreAlgorithm : public ::testing::TestWithParam<FusionAlgorithm> {};

// GIVEN a node set to one algorithm, at rest then swinging 30 deg in pitch
// WHEN the two-node system runs 4 s
// THEN every update's before, after and quaternion equal, bit for bit, the fusion class run
//      directly on the node's calibrated samples from its level-start state; the level start finds
//      the inclination the Mahony-EKF's does, within the chips' offsets of the truth, and the
//      estimate follows the truth
TEST_P(NodeCoreAlgorithm, GivenAnAlgorithmWhenTheNodeRunsThenItsOutputIsThatFilterBitForBit) {
  const FusionAlgorithm a = GetParam();
  for (sim::Node n : {sim::Node::kUpperArm, sim::Node::kForearm}) {
    const RunCheck r = run_node(a, false, n);
    EXPECT_GT(r.updates, 2500) << fusion::algorithmName(a);
    EXPECT_EQ(r.mismatches, 0) << fusion::algorithmName(a);
    EXPECT_GT(r.mag_used, 0) << fusion::algorithmName(a);
    // The chips' accelerometer offsets tilt every level start by the same few degrees: each
    // filter's start inclination agrees with the Mahony-EKF's (the same mean specific force).
    const RunCheck ekf = run_node(FusionAlgorithm::kMahonyEkf, false, n);
    EXPECT_NEAR(r.start_tilt_rad, ekf.start_tilt_rad, 0.01 * kDeg) << fusion::algorithmName(a);
    EXPECT_LT(r.start_tilt_rad, 5.0 * kDeg) << fusion::algorithmName(a);
    EXPECT_LT(r.worst_tilt_rad, 8.0 * kDeg) << fusion::algorithmName(a);
  }
}

// GIVEN a master whose magnetometer answers with a wrong id at power-up, and one algorithm
// WHEN the system runs
// THEN the master's filter runs 6-axis: its output equals the filter run directly with the
//      magnetometer switched off, bit for bit, and never reports using the magnetometer; the
//      selected filter's own parameters say so; the slave still uses its magnetometer
TEST_P(NodeCoreAlgorithm, GivenAFailedMagnetometerWhenTheNodeRunsThenTheFilterRunsSixAxis) {
  const FusionAlgorithm a = GetParam();
  const RunCheck master = run_node(a, true, sim::Node::kUpperArm);
  EXPECT_GT(master.updates, 2500) << fusion::algorithmName(a);
  EXPECT_EQ(master.mismatches, 0) << fusion::algorithmName(a);
  EXPECT_EQ(master.mag_used, 0) << fusion::algorithmName(a);
  EXPECT_LT(master.start_tilt_rad, 5.0 * kDeg) << fusion::algorithmName(a);
  const RunCheck slave = run_node(a, true, sim::Node::kForearm);
  EXPECT_EQ(slave.mismatches, 0) << fusion::algorithmName(a);
  EXPECT_GT(slave.mag_used, 0) << fusion::algorithmName(a);

  host::SimulatedSystemParams p;
  for (auto& nd : p.node) nd.firmware.algorithm = a;
  p.node[0].mag.wia = 0x00;
  host::SimulatedSystem sys(p);
  sys.step(host::synthetic_sample({}, {}, 0));
  const NodeCore& core = sys.core(sim::Node::kUpperArm);
  EXPECT_EQ(core.mag_status(), drivers::Status::kWrongId);
  switch (a) {
    case FusionAlgorithm::kMahonyEkf:
      EXPECT_FALSE(core.fusion().params().mahony.use_magnetometer);
      break;
    case FusionAlgorithm::kMahony:
      EXPECT_FALSE(core.mahony().params().use_magnetometer);
      break;
    case FusionAlgorithm::kMadgwick:
      EXPECT_FALSE(core.madgwick().params().use_magnetometer);
      break;
    case FusionAlgorithm::kVqf:
      EXPECT_FALSE(core.vqf().params().use_magnetometer);
      break;
  }
  EXPECT_TRUE(core.params().fusion.mahony.use_magnetometer);  // the node's own params unchanged
}

// GIVEN VQF with a short heading time constant and no disturbance rejection, so its heading gain
//       per magnetometer sample (which depends on the magnetometer's period) acts within the run
// WHEN the node runs
// THEN its output equals VQF run directly with the AK8975 driver's 10 ms period, bit for bit
TEST(NodeCore, GivenVqfWithAShortHeadingTimeConstantWhenRunThenItMatchesTheMagnetometersPeriod) {
  NodeParams fw;
  fw.vqf.tau_mag_s = 0.2f;
  fw.vqf.mag_dist_rejection = false;
  fw.vqf.declination_rad = 0.5f;  // a heading the filter has to turn to
  for (sim::Node n : {sim::Node::kUpperArm, sim::Node::kForearm}) {
    const RunCheck r = run_node(FusionAlgorithm::kVqf, false, n, fw);
    EXPECT_GT(r.updates, 2500);
    EXPECT_EQ(r.mismatches, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(AllFilters, NodeCoreAlgorithm, ::testing::ValuesIn(kAll),
                         [](const ::testing::TestParamInfo<FusionAlgorithm>& info) {
                           return std::string(fusion::algorithmName(info.param));
                         });

// GIVEN each algorithm
// WHEN its name is asked for and parsed back
// THEN it is the scenario key's value, and the node's default is the Mahony-EKF
TEST(NodeCore, GivenEachAlgorithmWhenNamedThenTheNamesAreTheScenarioValues) {
  EXPECT_STREQ(fusion::algorithmName(FusionAlgorithm::kMahonyEkf), "mahony_ekf");
  EXPECT_STREQ(fusion::algorithmName(FusionAlgorithm::kMahony), "mahony");
  EXPECT_STREQ(fusion::algorithmName(FusionAlgorithm::kMadgwick), "madgwick");
  EXPECT_STREQ(fusion::algorithmName(FusionAlgorithm::kVqf), "vqf");
  for (FusionAlgorithm a : fusion::kAlgorithms) {
    FusionAlgorithm back = FusionAlgorithm::kMahonyEkf;
    EXPECT_TRUE(fusion::parseAlgorithm(fusion::algorithmName(a), back));
    EXPECT_EQ(back, a);
  }
  FusionAlgorithm unchanged = FusionAlgorithm::kVqf;
  EXPECT_FALSE(fusion::parseAlgorithm("kalman", unchanged));
  EXPECT_EQ(unchanged, FusionAlgorithm::kVqf);
  EXPECT_EQ(NodeParams{}.algorithm, FusionAlgorithm::kMahonyEkf);
}

}  // namespace
}  // namespace armtwin::firmware::node
