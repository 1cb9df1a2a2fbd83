// libFuzzer target: arbitrary text through the `armtwin log` format and CSV readers
// (imu_log_fuzz_check.hpp).
#include "tests/experiments/recordings/fuzz/imu_log_fuzz_check.hpp"
#include "tests/support/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return armtwin::test::fuzz_verdict("log reader", armtwin::experiments::fuzz::check_imu_log(data, size));
}
