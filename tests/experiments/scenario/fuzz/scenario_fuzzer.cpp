// libFuzzer target: arbitrary text through the scenario reader; a broken contract
// (scenario_fuzz_check.hpp) traps, so the fuzzer saves the input.
#include <console_bridge/console.h>

#include <cstdio>

#include "tests/experiments/scenario/fuzz/scenario_fuzz_check.hpp"

// urdfdom 3.0 leaks parts of a model it gives up on (inside urdf::parseURDF, not armtwin's code).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:liburdfdom_model\n";
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // urdfdom reports every parse problem on the console (a scenario may name any file as its URDF).
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string error = armtwin::experiments::fuzz::check_scenario_text(data, size);
  if (!error.empty()) {
    std::fprintf(stderr, "scenario reader contract broken: %s\n", error.c_str());
    __builtin_trap();
  }
  return 0;
}
