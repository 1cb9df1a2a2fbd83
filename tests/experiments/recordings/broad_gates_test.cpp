// Accuracy gates on real data (ctest label "gates"): the firmware's fusion with its robust defaults
// on the six shipped BROAD trials, run and scored as `armtwin log` runs them (score_log: float,
// from the first sample, the BROAD rule after the EKF). A trial passes if its total RMS error is at
// most twice the published figure of the benchmark's best Mahony setting on it and at most 10 deg
// (experiments/data/README.md, "Reference figures"). The paper's exact algorithm keeps its own
// gates on the simulated scenarios (tests/experiments/gates/project_gates_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "experiments/recordings/log_run.hpp"

namespace armtwin::experiments {
namespace {

struct GateTrial {
  const char* file;
  double benchmark_mahony_total_deg;  // README "Reference figures", Mahony column, total
};

const GateTrial kGateTrials[] = {
    {"02_undisturbed_slow_rotation_B.csv", 2.97},  {"06_undisturbed_fast_rotation_A.csv", 4.29},
    {"15_undisturbed_fast_translation_A.csv", 9.20}, {"24_disturbed_tapping_A.csv", 2.15},
    {"30_disturbed_stationary_magnet_C.csv", 10.93}, {"33_disturbed_attached_magnet_2cm.csv", 10.96},
};

class BroadGates : public ::testing::TestWithParam<GateTrial> {};

// GIVEN a shipped BROAD trial, WHEN the firmware's default fusion runs it, THEN its total RMS
// after the EKF is within min(2 x benchmark Mahony, 10 deg).
TEST_P(BroadGates, GivenTrialWhenRunWithTheFirmwareDefaultsThenWithinTwiceBenchmarkAndTenDeg) {
  const GateTrial& t = GetParam();
  const ImuLog log = read_trial(std::string(ARMTWIN_BINARY_DIR) + "/data/broad/" + t.file);
  const LogScore s = score_log(log, LogFusionParams{});
  const double limit = std::min(2.0 * t.benchmark_mahony_total_deg, 10.0);
  std::printf("%s: total %.2f deg (heading %.2f, inclination %.2f), gate %.2f deg\n", t.file,
              s.after.total_deg, s.after.heading_deg, s.after.inclination_deg, limit);
  EXPECT_LE(s.after.total_deg, limit) << t.file;
  EXPECT_GT(s.scored, 1000) << t.file;
}

INSTANTIATE_TEST_SUITE_P(Broad, BroadGates, ::testing::ValuesIn(kGateTrials));

// GIVEN the paper's exact algorithm on the two trials whose failure motivated the robust parts,
// WHEN run, THEN it still fails them as recorded in docs/fusion.md (77 and 92 deg): the robust
// defaults are what the gates above measure, not a retuned paper filter.
TEST(BroadGates, GivenThePapersAlgorithmWhenRunOnTrials15And30ThenItFailsTheGate) {
  for (const char* file :
       {"15_undisturbed_fast_translation_A.csv", "30_disturbed_stationary_magnet_C.csv"}) {
    const ImuLog log = read_trial(std::string(ARMTWIN_BINARY_DIR) + "/data/broad/" + file);
    const LogScore s = score_log(log, fusion::paperMahonyEkfParams<fusion::Scalar>());
    EXPECT_GT(s.after.total_deg, 50.0) << file;
  }
}

}  // namespace
}  // namespace armtwin::experiments
