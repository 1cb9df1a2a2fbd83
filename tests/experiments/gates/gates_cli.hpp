// `armtwin gates` in-process: the same registration the executable uses, stdout and stderr
// captured.
#pragma once

#include "experiments/cli/gates_command.hpp"
#include "experiments/runner/run_config.hpp"
#include "experiments/runner/runner.hpp"
#include "experiments/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace armtwin::test {

// A gated scenario for the gates' tests: 2.6 s at rest, scored after the level start.
inline constexpr const char* kRestShortScenario = R"(
[scenario]
name = "rest_short"
seed = 3
[truth]
scene = "arm"
[motion]
kind = "rest"
duration = "2.6 s"
[scoring]
window = ["1.3 s", "10 s"]
)";

// A [[gate]] table on `metric` of the run of `scenario_file`; `rest` (threshold, comparison, ...)
// from its line 4 on.
inline std::string gate(const std::string& scenario_file, const std::string& metric,
                        const std::string& rest) {
  return "[[gate]]\nscenario = \"" + scenario_file + "\"\nmetric = \"" + metric + "\"\n" + rest;
}

// The forearm's total error after the EKF, RMS [deg], of the scenario file's run, worked out by
// the runner directly.
inline double forearm_total_rms_deg(const std::string& scenario_file) {
  const experiments::Scenario s = experiments::load_scenario(scenario_file);
  return experiments::run_scenario(s, experiments::load_run_config(s), experiments::RunOutputs{})
      .to_json()["nodes"]["forearm"]["after"]["total"]["rms_deg"];
}

// Two gates on the forearm's total RMS of `scenario_file`: the first at twice `rms` (passes), the
// second at half of it (fails) with the TOML string `why_toml` as its reason.
inline std::string passing_and_failing_gates(const std::string& scenario_file, double rms,
                                             const std::string& why_toml) {
  const std::string metric = "/nodes/forearm/after/total/rms_deg";
  return gate(scenario_file, metric, "threshold = " + std::to_string(rms * 2) + "\n\n") +
         gate(scenario_file, metric,
              "threshold = " + std::to_string(rms / 2) + "\nwhy = " + why_toml + "\n");
}

inline int run_gates_cli(const std::vector<std::string>& args, std::string* out, std::string* err) {
  CLI::App app("armtwin");
  std::map<const CLI::App*, std::function<int()>> actions;
  experiments::cli::register_gates_command(
      app, [&](CLI::App* sub, std::function<int()> f) { actions[sub] = std::move(f); });
  std::vector<std::string> argv_s = {"armtwin"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<const char*> argv;
  for (const auto& a : argv_s) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  int rc = -1;
  for (auto* sub : app.get_subcommands()) rc = actions.at(sub)();
  *out = ::testing::internal::GetCapturedStdout();
  *err = ::testing::internal::GetCapturedStderr();
  return rc;
}

}  // namespace armtwin::test
