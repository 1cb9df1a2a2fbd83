// The EKF sweep against a second implementation (the full runner) and against the closed-form
// limit of a Kalman filter whose measurement noise vanishes.
#include "experiments/suite/ekf_sweep.hpp"

#include "experiments/runner/run_config.hpp"
#include "experiments/runner/runner.hpp"
#include "experiments/scenario/scenario.hpp"
#include "tests/experiments/runner/runner_test_util.hpp"
#include "tests/experiments/tuning/tuning_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

namespace armtwin::experiments::suite {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// The suite's short rig configuration: two 30 deg swings about y, scored from 2 s to 4 s.
std::string short_rig_scenario(uint64_t seed) {
  return R"(
[scenario]
name = "sweep_rig_pitch"
seed = )" +
         std::to_string(seed) +
         R"(
[truth]
scene = "rig"
physics_dt = "0.1 ms"
)" + testing::kRigSwingsAboutY +
         R"(max_step_rate = "400 steps/s"
step_accel = "2000 steps/s^2"
[fusion]
level_calibration = true
[scoring]
window = ["2 s", "4 s"]
)";
}

class EkfSweep : public tuning::testing::RecordedStreamTest<EkfSweep> {
 protected:
  static void SetUpTestSuite() {
    record(parse_scenario(short_rig_scenario(6), "tests/sweep_rig_pitch.toml"));
    run_ = new RunResult(run_scenario(*sc_, *rc_, RunOutputs{}));
  }
  static void TearDownTestSuite() {
    delete run_;
    RecordedStreamTest::TearDownTestSuite();
  }
  static inline RunResult* run_ = nullptr;
};

TEST_F(EkfSweep, GivenTheRunsOwnParametersThenTheCellReproducesTheRunnersRigScores) {
  // GIVEN a one-cell grid holding the parameters the rig run was made with
  EkfSweepParams p;
  p.r0_rad2 = {stream_->node[0].params.ekf.r0_rad2[0]};
  p.q_rad2_s = {stream_->node[0].params.ekf.q_rad2_s[0]};
  p.settle_band_rad = rc_->settle_band_rad;
  // WHEN the stream is swept
  const EkfSweepResult r = run_ekf_sweep({stream_}, {"pitch"}, p);
  // THEN before and after equal the runner's scores of the same run: the window's error std of
  // the exercised angle and the moves' mean overshoot and offset, averaged over both nodes
  ASSERT_EQ(r.cells.size(), 1u);
  ASSERT_FALSE(run_->rig_moves.empty());
  const int axis = run_->rig_axis;
  ASSERT_EQ(axis, 1);
  const EkfSweepFigures got[2] = {r.streams[0].before, r.cells[0].after[0]};
  for (int m = 0; m < 2; ++m) {
    double sd = 0.0, over = 0.0, off = 0.0;
    int count = 0;
    for (int n = 0; n < 2; ++n) {
      sd += run_->node[n][m].rpy[axis].stddev();
      for (const RigMove& mv : run_->rig_moves) {
        over += mv.est[n][m].overshoot_rad;
        off += std::abs(mv.est[n][m].offset_rad);
        ++count;
      }
    }
    EXPECT_NEAR(got[m].std_deg, sd / 2.0 * kRadToDeg, 1e-12) << kMethodKeys[m];
    EXPECT_NEAR(got[m].overshoot_deg, over / count * kRadToDeg, 1e-12) << kMethodKeys[m];
    EXPECT_NEAR(got[m].offset_deg, off / count * kRadToDeg, 1e-12) << kMethodKeys[m];
  }
}

TEST_F(EkfSweep, GivenAVanishingMeasurementNoiseThenTheEkfFollowsMahony) {
  // GIVEN R far below Q*dt: the Kalman gain tends to the identity, so with H = I the EKF's state
  // is its measurement, Mahony's angles
  EkfSweepParams p;
  p.r0_rad2 = {1e-14};
  p.q_rad2_s = {1e-2};
  // WHEN swept
  const EkfSweepResult r = run_ekf_sweep({stream_}, {"pitch"}, p);
  // THEN after equals before to well below the figures' size
  const EkfSweepFigures& b = r.streams[0].before;
  const EkfSweepFigures& a = r.cells[0].after[0];
  EXPECT_NEAR(a.std_deg, b.std_deg, 1e-3 * b.std_deg + 1e-5);
  EXPECT_NEAR(a.overshoot_deg, b.overshoot_deg, 1e-3);
  EXPECT_NEAR(a.offset_deg, b.offset_deg, 1e-3);
}

TEST_F(EkfSweep, GivenALargerMeasurementNoiseThenTheErrorStdFalls) {
  // GIVEN the same Q and R a thousand times larger: a smaller steady gain smooths more
  EkfSweepParams p;
  p.r0_rad2 = {1e-6, 1e-3};
  p.q_rad2_s = {1e-5};
  // WHEN swept
  const EkfSweepResult r = run_ekf_sweep({stream_}, {"pitch"}, p);
  // THEN the EKF's error std with the larger R is the lower one
  ASSERT_EQ(r.cells.size(), 2u);
  EXPECT_LT(r.cells[1].after[0].std_deg, r.cells[0].after[0].std_deg);
}

TEST_F(EkfSweep, GivenASavedRigStreamWhenLoadedThenTheRigSeriesAndTheSweepAreIdentical) {
  // GIVEN the rig stream written to a file and read back
  const std::string path =
      (std::filesystem::temp_directory_path() / "armtwin_ekf_sweep_rig.stream").string();
  save_stream(*stream_, path);
  const SensorStream loaded = load_stream(path);
  std::filesystem::remove(path);
  // THEN the rig's axis, command and true angle survive bit for bit
  EXPECT_EQ(loaded.rig_axis, stream_->rig_axis);
  EXPECT_EQ(loaded.rig_command_rad, stream_->rig_command_rad);
  EXPECT_EQ(loaded.rig_angle_rad, stream_->rig_angle_rad);
  // AND a sweep of either gives the same figures
  EkfSweepParams p;
  p.r0_rad2 = {1e-3};
  p.q_rad2_s = {1e-6};
  const EkfSweepResult a = run_ekf_sweep({stream_}, {"pitch"}, p);
  const EkfSweepResult b = run_ekf_sweep({&loaded}, {"pitch"}, p);
  EXPECT_EQ(a.cells[0].after[0].overshoot_deg, b.cells[0].after[0].overshoot_deg);
  EXPECT_EQ(a.cells[0].after[0].std_deg, b.cells[0].after[0].std_deg);
}

TEST(EkfSweepStatement, GivenTwoCellsOfOneRatioThenTheStatementCountsAndComparesThem) {
  // GIVEN two cells of Q/R = 0.01 /s, the first the default: it lowers the std and raises the
  // overshoot; the second lowers neither
  auto cell = [](double r0, double q, bool lower_std, bool raise_over, bool def) {
    return nlohmann::json{{"r0_rad2", r0},
                          {"q_rad2_s", q},
                          {"overshoot_after_deg", {0.2, 0.01}},
                          {"overshoot_change_deg", {0.05, 0.01}},
                          {"std_after_deg", {0.1, 0.01}},
                          {"std_change_deg", {-0.02, 0.001}},
                          {"lowers_std", lower_std},
                          {"lowers_overshoot", false},
                          {"raises_overshoot", raise_over},
                          {"raises_std", false},
                          {"default", def}};
  };
  nlohmann::json j;
  j["cells"] = {cell(1e-4, 1e-6, true, true, true), cell(1e-3, 1e-5, false, false, false)};
  j["cells_total"] = 2;
  // WHEN stated
  const std::string s = ekf_sweep_statement(j);
  // THEN the default's verdicts, the counts with their ratio, the equal-ratio comparison and the
  // trade-off are all there
  EXPECT_NE(s.find("lowers the error std beyond the seed spread (change -0.0200"), std::string::npos)
      << s;
  EXPECT_NE(s.find("raises the overshoot beyond the seed spread (change 0.050"), std::string::npos)
      << s;
  EXPECT_NE(s.find("lowers the error std beyond the seed spread in 1 (Q/R = 0.01 /s)"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("differ by at most 0.0000"), std::string::npos) << s;
  EXPECT_NE(s.find("In 1 cells it lowers the noise while raising the overshoot"), std::string::npos)
      << s;
}

TEST(EkfSweepMeanStd, GivenHandValuesThenTheSampleMeanAndStd) {
  // GIVEN 1, 2, 3, 4: mean 2.5, sample variance (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3
  const MeanStd m = mean_std({1.0, 2.0, 3.0, 4.0});
  // THEN
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_DOUBLE_EQ(m.std, std::sqrt(5.0 / 3.0));
  EXPECT_EQ(m.n, 4);
}

TEST(EkfSweepInput, GivenAnArmStreamThenItIsRefused) {
  // GIVEN a stream without a rig command
  SensorStream s;
  s.t_s = {0.0};
  // WHEN / THEN
  EXPECT_THROW(run_ekf_sweep({&s}, {"arm"}, EkfSweepParams{}), std::invalid_argument);
}

}  // namespace
}  // namespace armtwin::experiments::suite
