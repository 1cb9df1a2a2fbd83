// The project's own accuracy gates (experiments/gates/paper.toml) as a regression net for the
// paper's claims, and proof that they can fail: a degraded parameter set must fail its gate.
#include "experiments/gates/gates.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace armtwin::experiments::gates {
namespace {

TEST(ProjectGates, GivenTheCurrentFirmwareWhenThePaperGatesRunThenAllPass) {
  const GatesFile gf = load_gates("experiments/gates/paper.toml");
  ASSERT_GE(gf.gates.size(), 4u);
  const auto results = run_gates(gf, GatesOptions{0, "", true});
  std::fputs(gates_table(results).c_str(), stdout);
  for (const auto& r : results)
    EXPECT_TRUE(r.passed) << r.gate.scenario_path << " " << r.gate.metric << " = " << r.value
                          << " (" << r.gate.comparison << " " << r.gate.threshold << ")";
}

TEST(ProjectGates, GivenHugeMeasurementNoiseInTheEkfWhenGatedThenTheStaticGateFails) {
  // ekf_r0 = 10 rad^2 makes the EKF all but ignore Mahony: it integrates the gyro alone, so the
  // residual zero drift walks its heading off; the static heading gate must catch that.
  const GatesFile gf = load_gates("experiments/gates/degraded_check.toml");
  const auto results =
      run_gates(gf, GatesOptions{0, "experiments/gates/degraded_ekf_r0.toml", true});
  std::fputs(gates_table(results).c_str(), stdout);
  ASSERT_FALSE(results.empty());
  EXPECT_FALSE(all_passed(results));
  // The same gates with the shipped parameters pass, so it is the parameters that fail them.
  EXPECT_TRUE(all_passed(run_gates(gf, GatesOptions{0, "", true})));
}

}  // namespace
}  // namespace armtwin::experiments::gates
