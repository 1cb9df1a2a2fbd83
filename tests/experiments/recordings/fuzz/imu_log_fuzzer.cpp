// libFuzzer target: arbitrary text through the `armtwin log` format and CSV readers; a broken
// contract (imu_log_fuzz_check.hpp) traps, so the fuzzer saves the input.
#include <cstdio>

#include "tests/experiments/recordings/fuzz/imu_log_fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string error = armtwin::experiments::fuzz::check_imu_log(data, size);
  if (!error.empty()) {
    std::fprintf(stderr, "log reader contract broken: %s\n", error.c_str());
    __builtin_trap();
  }
  return 0;
}
