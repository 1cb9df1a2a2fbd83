// libFuzzer target: arbitrary files through the twin's raw log reader (raw_log_fuzz_check.hpp).
#include "tests/experiments/twin/fuzz/raw_log_fuzz_check.hpp"
#include "tests/support/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return armtwin::test::fuzz_verdict("raw log reader", armtwin::experiments::twin::fuzz::check_raw_log(data, size));
}
