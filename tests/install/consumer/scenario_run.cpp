// A shipped scenario through the installed evaluation library (armtwin::experiments_runner): the
// 20 s static gate scenario, physics, chips, firmware and scoring, as `armtwin run` does it.
// argv: the scenario, the arm model the data directory must supply.
#include "experiments/runner/run_config.hpp"
#include "experiments/runner/runner.hpp"
#include "experiments/scenario/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: scenario_run SCENARIO EXPECTED_URDF\n");
    return 2;
  }
  namespace ex = armtwin::experiments;
  const ex::Scenario sc = ex::load_scenario(argv[1]);
  const ex::RunConfig rc = ex::load_run_config(sc);
  const ex::RunResult r = ex::run_scenario(sc, rc, ex::RunOutputs{});
  // The file says: 20 s, scored over [2 s, 20 s) at the firmware's 1 kHz, i.e. 18000 ticks; the
  // arm rests in the zero pose, so every true angle is 0 and the errors are the estimates.
  const ex::NodeScore& upper_after = r.node[0][ex::kAfter];
  const double roll_max_deg = upper_after.rpy[0].max_abs() * 180.0 / M_PI;
  std::printf("%s: model %s, %.1f s, %lld scored ticks, upper arm roll after the EKF %.4f deg\n",
              sc.name.c_str(), sc.truth.arm_urdf_path.c_str(), r.duration_s,
              static_cast<long long>(r.scored_samples), roll_max_deg);
  const bool ok = sc.name == "gate_static" && sc.truth.arm_urdf_path == argv[2] &&
                  std::abs(r.duration_s - 20.0) < 1e-9 && r.scored_samples == 18000 &&
                  roll_max_deg < 0.5;
  return ok ? 0 : 1;
}
