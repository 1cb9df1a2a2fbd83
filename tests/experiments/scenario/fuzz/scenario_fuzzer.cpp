// libFuzzer target: arbitrary text through the scenario reader (scenario_fuzz_check.hpp).
#include "tests/experiments/scenario/fuzz/scenario_fuzz_check.hpp"
#include "tests/support/fuzz_target.hpp"
#include "tests/support/urdfdom_fuzzing.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return armtwin::test::fuzz_verdict("scenario reader", armtwin::experiments::fuzz::check_scenario_text(data, size));
}
