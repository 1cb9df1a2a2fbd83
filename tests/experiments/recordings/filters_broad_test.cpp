// The Madgwick and VQF filters on the six BROAD trials that ship with the project, run and scored
// by score_log_estimate as the Mahony-EKF is (experiments/recordings/log_run.hpp): float, from the
// first sample, each step's dt from the rows' times, the BROAD error split as an RMS over the
// scored rows with a reference. VQF is checked against the published VQF figures on these trials
// (experiments/data/README.md, docs/recordings.md); Madgwick has no published figures on them,
// so its figures are a regression (see below).
#include <gtest/gtest.h>

#include <string>

#include "experiments/recordings/log_run.hpp"

namespace armtwin::experiments {
namespace {

// The figures of one filter over a whole trial, through the library's own run and scoring.
RmsSplit score(const ImuLog& log, LogAlgorithm algorithm) {
  LogFilter f;
  f.algorithm = algorithm;
  return score_log_estimate(log, f);
}

struct Trial {
  const char* file;
  RmsSplit vqf;       // README "Reference figures", VQF column (the published VQF, defaults)
  RmsSplit madgwick;  // this test's run when it was written (2 decimals)
};

std::string trial_path(const Trial& t) {
  return std::string(ARMTWIN_BINARY_DIR) + "/data/broad/" + t.file;
}

// Each of the three figures within `tol_deg` of the expected one.
void expect_figures(const RmsSplit& got, const RmsSplit& want, double tol_deg, const char* file) {
  EXPECT_NEAR(got.total_deg, want.total_deg, tol_deg) << file;
  EXPECT_NEAR(got.heading_deg, want.heading_deg, tol_deg) << file;
  EXPECT_NEAR(got.inclination_deg, want.inclination_deg, tol_deg) << file;
}

const Trial kTrials[] = {
    {"02_undisturbed_slow_rotation_B.csv", {1.38, 1.31, 0.43}, {1.68, 1.55, 0.65}},
    {"06_undisturbed_fast_rotation_A.csv", {4.03, 3.95, 0.80}, {3.83, 3.47, 1.63}},
    {"15_undisturbed_fast_translation_A.csv", {2.31, 2.26, 0.47}, {22.97, 22.07, 6.43}},
    {"24_disturbed_tapping_A.csv", {1.55, 1.42, 0.61}, {1.91, 1.46, 1.23}},
    {"30_disturbed_stationary_magnet_C.csv", {2.57, 2.25, 1.25}, {7.26, 3.41, 6.41}},
    {"33_disturbed_attached_magnet_2cm.csv", {3.75, 3.70, 0.60}, {7.77, 5.33, 5.65}},
};

class BroadFilters : public ::testing::TestWithParam<Trial> {};

// GIVEN a shipped BROAD trial, WHEN our float VQF with its default parameters runs it from the
// first sample and is scored with the BROAD rule, THEN total, heading and inclination RMS lie
// within 0.1 deg of the figures the published VQF gives on the same trial (README, two decimals).
TEST_P(BroadFilters, GivenTrialWhenRunAsVqfDefaultsThenReferenceFiguresReproduced) {
  const Trial& t = GetParam();
  const RmsSplit r = score(read_trial(trial_path(t)), LogAlgorithm::kVqf);
  expect_figures(r, t.vqf, 0.1, t.file);
}

// GIVEN a shipped BROAD trial, WHEN our float Madgwick with its default parameters (beta 0.041
// rad/s, gates as Mahony's) runs it the same way, THEN its figures equal the ones this run gave
// when the test was written, within 0.05 deg. No published Madgwick figures exist for these
// trials with these settings, so this is a regression: it catches a change in the filter, the
// reader or the scoring, not an error against an outside reference. 0.05 deg leaves room for a
// different compiler's float rounding, and is well below any change in the filter's behaviour.
TEST_P(BroadFilters, GivenTrialWhenRunAsMadgwickDefaultsThenMeasuredFiguresHold) {
  const Trial& t = GetParam();
  const RmsSplit r = score(read_trial(trial_path(t)), LogAlgorithm::kMadgwick);
  expect_figures(r, t.madgwick, 0.05, t.file);
}

INSTANTIATE_TEST_SUITE_P(SixTrials, BroadFilters, ::testing::ValuesIn(kTrials),
                         [](const ::testing::TestParamInfo<Trial>& info) {
                           std::string name = "T";
                           name.append(info.param.file, 2);
                           return name;
                         });

}  // namespace
}  // namespace armtwin::experiments
