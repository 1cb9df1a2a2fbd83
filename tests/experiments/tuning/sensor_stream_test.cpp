// Fusion-only evaluation of a recorded stream against the full runner (physics, chips, drivers,
// firmware): the same errors bit for bit, with the recorded gains and with other gains.
#include "experiments/tuning/sensor_stream.hpp"

#include "experiments/scenario/scenario.hpp"
#include "experiments/tuning/tuner.hpp"
#include "tuning_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

namespace armtwin::experiments {
namespace {

void expect_same(const RunningStats& a, const RunningStats& b, const char* what) {
  EXPECT_EQ(a.count(), b.count()) << what;
  EXPECT_EQ(a.mean(), b.mean()) << what;
  EXPECT_EQ(a.rms(), b.rms()) << what;
  EXPECT_EQ(a.max_abs(), b.max_abs()) << what;
  EXPECT_EQ(a.stddev(), b.stddev()) << what;
}

void expect_same(const NodeScore& a, const NodeScore& b, bool euler, bool quaternion) {
  if (euler) {
    for (int k = 0; k < 3; ++k) {
      expect_same(a.rpy[k], b.rpy[k], kAngleKeys[k]);
      EXPECT_EQ(a.drift[k].slope_per_s(), b.drift[k].slope_per_s());
    }
  }
  if (quaternion) {
    expect_same(a.total, b.total, "total");
    expect_same(a.heading, b.heading, "heading");
    expect_same(a.inclination, b.inclination, "inclination");
  }
}

class StreamVsRunner : public tuning::testing::RecordedStreamTest<StreamVsRunner> {
 protected:
  static void SetUpTestSuite() {
    record(parse_scenario(tuning::testing::short_elbow_scenario(17),
                          "tests/experiments/tuning/short_elbow.toml"));
  }
  static std::array<fusion::MahonyEkfParams<float>, 2> recorded() {
    return {stream_->node[0].params, stream_->node[1].params};
  }
};

TEST_F(StreamVsRunner, GivenTheRecordedGainsWhenReplayedThenErrorsEqualTheRunnersBitForBit) {
  const RunResult r = run_scenario(*sc_, *rc_, RunOutputs{});
  ASSERT_GT(r.scored_samples, 1500);  // the window holds the motion
  const StreamScore s = evaluate_stream(*stream_, recorded());
  for (int n = 0; n < 2; ++n)
    for (int m = 0; m < 2; ++m) expect_same(s[n][m], r.node[n][m], true, true);
  // Mahony alone (no EKF run) gives the same "before" errors.
  StreamScoreOptions before_only;
  before_only.method[kAfter] = false;
  const StreamScore b = evaluate_stream(*stream_, recorded(), before_only);
  for (int n = 0; n < 2; ++n) expect_same(b[n][kBefore], r.node[n][kBefore], true, true);
}

TEST_F(StreamVsRunner, GivenOtherGainsWhenReplayedThenErrorsEqualAFirmwareRunWithThoseGains) {
  RunConfig rc = *rc_;
  auto p = recorded();
  for (int n = 0; n < 2; ++n) {
    for (auto* q : {&rc.system.node[n].firmware.fusion, &p[n]}) {
      q->mahony.kp = 4.0f;
      q->mahony.ki = 0.02f;
      q->ekf.r0_rad2 = fusion::Vec3<float>(2e-3f, 5e-4f, 1e-3f);
      q->ekf.q_rad2_s = fusion::Vec3<float>::Constant(3e-4f);
      q->ekf.r_accel_gain = 100.0f;
    }
  }
  const RunResult r = run_scenario(*sc_, rc, RunOutputs{});
  const StreamScore s = evaluate_stream(*stream_, p);
  for (int n = 0; n < 2; ++n)
    for (int m = 0; m < 2; ++m) expect_same(s[n][m], r.node[n][m], true, true);
  // And the gains matter: the recorded ones give other errors.
  const StreamScore d = evaluate_stream(*stream_, recorded());
  EXPECT_NE(d[1][kAfter].total.rms(), s[1][kAfter].total.rms());
}

TEST_F(StreamVsRunner, GivenASavedStreamWhenLoadedThenItReplaysIdentically) {
  const auto path =
      (std::filesystem::temp_directory_path() / "armtwin_stream_test.stream").string();
  save_stream(*stream_, path);
  const SensorStream l = load_stream(path);
  EXPECT_EQ(l.ticks(), stream_->ticks());
  EXPECT_EQ(l.seed, 17u);
  EXPECT_EQ(l.scenario, "short_elbow");
  EXPECT_EQ(l.node[1].start_tick, stream_->node[1].start_tick);
  const StreamScore a = evaluate_stream(*stream_, recorded());
  const StreamScore b = evaluate_stream(l, recorded());
  for (int n = 0; n < 2; ++n)
    for (int m = 0; m < 2; ++m) expect_same(a[n][m], b[n][m], true, true);
  // A truncated file is refused with its name.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  try {
    (void)load_stream(path);
    FAIL() << "truncated stream accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  std::filesystem::remove(path);
}

// EKF parameter sets that differ from the recorded ones in every EKF field the tuner can set.
std::vector<std::array<fusion::MahonyEkfParams<float>, 2>> ekf_variants(
    std::array<fusion::MahonyEkfParams<float>, 2> base) {
  std::vector<std::array<fusion::MahonyEkfParams<float>, 2>> out{base};
  for (int v = 0; v < 3; ++v) {
    auto p = base;
    for (int n = 0; n < 2; ++n) {
      p[n].ekf.q_rad2_s = fusion::Vec3<float>(1e-4f * (v + 1), 3e-5f, 2e-3f / (v + 1));
      p[n].ekf.r0_rad2 = fusion::Vec3<float>(1e-3f, 5e-5f * (v + 1), 4e-4f);
      p[n].ekf.r_accel_gain = 20.0f + 300.0f * v;
      p[n].ekf.r_accel_deadzone = 0.005f * v;
    }
    out.push_back(p);
  }
  return out;
}

TEST_F(StreamVsRunner,
       GivenOnlyEkfParamsVariedWhenEvaluatedWithTheMahonyCacheThenEqualsTheFullReplay) {
  // GIVEN caches of the stream: with the recorded Mahony parameters, and with others (kp, ki,
  // and the bias-corrected gyro feeding the EKF, whose input then depends on Mahony's integral)
  auto other = recorded();
  for (auto& p : other) {
    p.mahony.kp = 2.5f;
    p.mahony.ki = 0.05f;
    p.ekf_uses_bias_corrected_gyro = true;
  }
  for (const auto& mahony_params : {recorded(), other}) {
    const MahonyCache cache(*stream_, mahony_params);
    for (const auto& params : ekf_variants(mahony_params)) {
      ASSERT_TRUE(cache.matches(params));
      for (int every : {1, 3}) {
        for (int methods = 1; methods <= 3; ++methods) {
          StreamScoreOptions so;
          so.method[kBefore] = (methods & 1) != 0;
          so.method[kAfter] = (methods & 2) != 0;
          so.score_every = every;
          // WHEN the cached replay (EKF only) and the full replay score the same parameters
          const StreamScore full = evaluate_stream(*stream_, params, so);
          const StreamScore fast = evaluate_stream(*stream_, params, so, &cache);
          // THEN every error statistic, Euler and quaternion, before and after, is the same bits
          for (int n = 0; n < 2; ++n) {
            for (int m = 0; m < 2; ++m) {
              if (!so.method[m]) continue;
              ASSERT_GT(full[n][m].total.count(), 100);
              expect_same(fast[n][m], full[n][m], true, true);
            }
          }
        }
      }
    }
  }
  // And the EKF parameters matter (the cache does not freeze the "after" estimate).
  const MahonyCache cache(*stream_, recorded());
  const auto v = ekf_variants(recorded());
  EXPECT_NE(evaluate_stream(*stream_, v[0], {}, &cache)[1][kAfter].total.rms(),
            evaluate_stream(*stream_, v[2], {}, &cache)[1][kAfter].total.rms());
}

TEST_F(StreamVsRunner, GivenAMahonyCacheWhenMahonyParamsOrTheStreamDifferThenItIsRefused) {
  // GIVEN a cache made with the recorded parameters
  const MahonyCache cache(*stream_, recorded());
  // WHEN a Mahony parameter (or the EKF's gyro input) differs THEN it does not match and
  // evaluation with it throws instead of scoring a stale Mahony run
  for (int what = 0; what < 3; ++what) {
    auto p = recorded();
    if (what == 0) p[1].mahony.kp = std::nextafter(p[1].mahony.kp, 1e9f);
    if (what == 1) p[0].mahony.ki += 0.01f;
    if (what == 2) p[1].ekf_uses_bias_corrected_gyro = !p[1].ekf_uses_bias_corrected_gyro;
    EXPECT_FALSE(cache.matches(p)) << what;
    EXPECT_THROW((void)evaluate_stream(*stream_, p, {}, &cache), std::invalid_argument) << what;
  }
  // WHEN used with another stream (a copy is another stream) THEN refused too
  const SensorStream copy = *stream_;
  EXPECT_THROW((void)evaluate_stream(copy, recorded(), {}, &cache), std::invalid_argument);
}

TEST_F(StreamVsRunner, GivenTheCalibrationWhenRecordedThenTheNodesStartAfterBootAndOneSecond) {
  // Boot ~0.11 s, then 1000 calibration ticks: the level start falls near 1.11 s.
  for (int n = 0; n < 2; ++n) {
    ASSERT_GE(stream_->node[n].start_tick, 0);
    const double t = stream_->t_s[static_cast<size_t>(stream_->node[n].start_tick)];
    EXPECT_GT(t, 1.0);
    EXPECT_LT(t, 1.25);
  }
}

TEST(RecordStream, GivenAScenarioWhoseForearmHasNoImuWhenRecordedThenItThrowsTheRunsReason) {
  // GIVEN a rest whose forearm IMU is absent: the run fails, its stream would hold no forearm tick
  const Scenario sc = parse_scenario(
      "[scenario]\nname = \"no_imu\"\nseed = 1\n[truth]\nscene = \"arm\"\n[motion]\n"
      "kind = \"rest\"\nduration = \"3 s\"\n[[faults]]\nnode = \"forearm\"\n"
      "chip = \"icm20602\"\nkind = \"absent\"\n",
      "no_imu.toml");
  // WHEN its stream is recorded THEN the reason comes out instead of a stream that scores as perfect
  try {
    (void)record_stream(sc, load_run_config(sc));
    FAIL() << "a failed run's stream was returned";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the forearm node never produced an attitude"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace armtwin::experiments
