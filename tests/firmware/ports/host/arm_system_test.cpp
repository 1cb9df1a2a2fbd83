// End to end with the physics truth: MuJoCo arm -> virtual chips -> both nodes' firmware -> host
// frames. The elbow's hinge axis is the upper arm's -y (models/arm.urdf), so a flexion theta is
// q_UF = Ry(-theta): the relative joint angle b must read -theta, a and c zero.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "firmware/ports/host/simulated_system.hpp"
#include "sim/truth/truth_generator.hpp"

namespace armtwin::firmware::host {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(ArmSystem, GivenTheElbowBendingAt20DegPerSecondWhenStreamedThenTheRelativeJointAngleTracksIt) {
  sim::TruthConfig tc;
  sim::ElbowRamp ramp;
  ramp.rate_rad_s = 20 * kDeg;
  ramp.from_rad = 0.0;
  ramp.to_rad = 90 * kDeg;
  ramp.hold_before_s = 1.5;  // boot (~0.11 s) and the 1 s calibration at rest
  ramp.hold_after_s = 1.0;
  tc.motion = ramp;
  sim::TruthGenerator truth(tc);
  int elbow = -1;
  for (std::size_t i = 0; i < truth.joint_names().size(); ++i) {
    if (truth.joint_names()[i] == "elbow_flexion") elbow = static_cast<int>(i);
  }
  ASSERT_GE(elbow, 0);

  SimulatedSystemParams p;
  p.seed = 77;
  for (auto& n : p.node) {
    // As in simulated_system_test: the accelerometers' static errors would tilt the level start.
    auto& e = n.imu.accel.enable;
    e.bias = e.turn_on_bias = e.scale_factor = e.misalignment = e.temperature = false;
    n.firmware.fusion.mahony.declination_rad = static_cast<float>(std::atan2(-2.58, 33.95));
  }
  SimulatedSystem sys(p);
  std::vector<double> elbow_at_ms;  // truth elbow angle by sample index
  sim::TruthSample s;
  int64_t frames = 0;
  double worst_b = 0, worst_ac = 0;
  while (truth.next(s)) {
    elbow_at_ms.push_back(s.q_joint[elbow]);
    sys.step(s);
    for (const HostFrame& f : sys.take_host_frames()) {
      ++frames;
      const auto k = static_cast<std::size_t>(f.header.t_us / 1000);
      ASSERT_LT(k, elbow_at_ms.size());
      worst_b = std::max(worst_b, std::abs(f.payload.joint_relative[1] + elbow_at_ms[k]));
      worst_ac = std::max({worst_ac, std::abs(double(f.payload.joint_relative[0])),
                           std::abs(double(f.payload.joint_relative[2]))});
    }
  }
  const double duration_s = static_cast<double>(elbow_at_ms.size()) * 1e-3;
  EXPECT_GT(duration_s, 6.9);  // 1.5 + 4.5 + 1 s plus the blends
  EXPECT_GT(frames, static_cast<int64_t>((duration_s - 1.2) * 500));
  EXPECT_EQ(sys.host_link().crc_errors + sys.host_link().lost, 0u);
  std::printf("worst |b + elbow| %.3f deg, worst |a|,|c| %.3f deg over %lld frames\n",
              worst_b / kDeg, worst_ac / kDeg, static_cast<long long>(frames));
  // Both nodes' fusion lags and noise, the forearm's centripetal acceleration: 1 deg
  // (measured 0.35 and 0.29 deg).
  EXPECT_LT(worst_b, 1 * kDeg);
  EXPECT_LT(worst_ac, 1 * kDeg);
}

}  // namespace
}  // namespace armtwin::firmware::host
