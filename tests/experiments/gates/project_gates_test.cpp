// The project's own accuracy gates (experiments/gates/paper.toml) as a regression net for the
// paper's claims, and proof that they can fail: degraded parameter sets must fail their gates.
#include "experiments/gates/gate_reports.hpp"
#include "experiments/gates/gates.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

namespace armtwin::experiments::gates {
namespace {

// The gates of paper.toml on one scenario.
GatesFile gates_on(const std::string& scenario_stem) {
  GatesFile gf = load_gates("experiments/gates/paper.toml");
  std::vector<Gate> keep;
  for (const auto& g : gf.gates)
    if (std::filesystem::path(g.scenario_path).stem() == scenario_stem) keep.push_back(g);
  gf.gates = keep;
  return gf;
}

bool failed(const std::vector<GateResult>& rs, const std::string& metric) {
  for (const auto& r : rs)
    if (r.gate.metric == metric) return !r.passed;
  ADD_FAILURE() << "no gate on " << metric;
  return false;
}

// GIVEN the current firmware WHEN paper.toml's gates run THEN all pass, and every metric of their
// runs equals the committed baseline (experiments/gates/baseline.csv): a change to the fusion,
// the sensors or the scoring shows here and, after `armtwin gates experiments/gates/paper.toml
// --baseline experiments/gates/baseline.csv --update-baseline`, in the diff of that file. One
// test for both, so the suite runs the gates' scenarios once.
TEST(ProjectGates, GivenTheCurrentFirmwareWhenThePaperGatesRunThenAllPassAndNoMetricChanged) {
  const GatesFile gf = load_gates("experiments/gates/paper.toml");
  ASSERT_GE(gf.gates.size(), 15u);
  std::vector<RunMetrics> runs;
  const auto results = run_gates(gf, GatesOptions{0, "", true}, &runs);
  std::fputs(gates_table(results).c_str(), stdout);
  for (const auto& r : results)
    EXPECT_TRUE(r.passed) << r.gate.scenario_path << " " << r.gate.metric << " = " << r.value
                          << " (" << r.gate.comparison << " " << r.gate.threshold << ")";
  const auto baseline = load_baseline("experiments/gates/baseline.csv");
  const auto now = baseline_rows(runs);
  ASSERT_GT(now.size(), 500u);
  // 1e-6 relative: far below any change of the fusion's parameters or code (those move these
  // figures by 1e-4 and more), above a last-bit difference of another machine's libm in the
  // physics, which reaches the float32 filters only as a rare flipped rounding.
  const auto changes = compare_baseline(baseline, now, 1e-6);
  EXPECT_TRUE(changes.empty())
      << baseline_changes_text(changes)
      << "if the change is meant: armtwin gates experiments/gates/paper.toml --baseline "
         "experiments/gates/baseline.csv --update-baseline";
}

TEST(ProjectGates, GivenThePapersExactAlgorithmWhenThePaperGatesRunThenAllPass) {
  // GIVEN the paper's algorithm (preset "paper") in place of the firmware's robust default
  const GatesFile gf = load_gates("experiments/gates/paper.toml");
  // WHEN its own gates run THEN all pass: the paper's claims hold for the paper's filter
  const auto results =
      run_gates(gf, GatesOptions{0, "experiments/gates/paper_algorithm.toml", true});
  std::fputs(gates_table(results).c_str(), stdout);
  for (const auto& r : results)
    EXPECT_TRUE(r.passed) << r.gate.scenario_path << " " << r.gate.metric << " = " << r.value
                          << " (" << r.gate.comparison << " " << r.gate.threshold << ")";
}

TEST(ProjectGates, GivenAnEkfThatIgnoresItsMeasurementWhenGatedThenTheStaticDriftGateFails) {
  // ekf_r0 = 1e6 rad^2: the EKF integrates the gyro alone and the residual zero drift shows.
  const auto results =
      run_gates(gates_on("gate_static"),
                GatesOptions{0, "experiments/gates/degraded_no_correction.toml", true});
  std::fputs(gates_table(results).c_str(), stdout);
  EXPECT_TRUE(failed(results, "/nodes/forearm/after/roll/drift_deg_per_min"));
}

TEST(ProjectGates, GivenAFiftyTimesHigherKpWhenGatedThenTheRigOvershootGatesFail) {
  const auto results = run_gates(gates_on("gate_rig_pitch"),
                                 GatesOptions{0, "experiments/gates/degraded_high_kp.toml", true});
  std::fputs(gates_table(results).c_str(), stdout);
  EXPECT_TRUE(failed(results, "/rig/moves/0/forearm/after/overshoot_deg"));
  EXPECT_TRUE(failed(results, "/rig/moves/0/upper_arm/after/overshoot_deg"));
}

}  // namespace
}  // namespace armtwin::experiments::gates
