// `armtwin gates` in-process: the same registration the executable uses, stdout and stderr
// captured.
#pragma once

#include "experiments/cli/gates_command.hpp"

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
