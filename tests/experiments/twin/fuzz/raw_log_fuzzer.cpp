// libFuzzer target: arbitrary files through the twin's raw log reader; a broken contract
// (raw_log_fuzz_check.hpp) traps, so the fuzzer saves the input.
#include <cstdio>

#include "tests/experiments/twin/fuzz/raw_log_fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string error = armtwin::experiments::twin::fuzz::check_raw_log(data, size);
  if (!error.empty()) {
    std::fprintf(stderr, "raw log reader contract broken: %s\n", error.c_str());
    __builtin_trap();
  }
  return 0;
}
