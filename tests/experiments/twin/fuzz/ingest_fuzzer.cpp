// libFuzzer target: arbitrary bytes, in fuzzed chunks, through the twin's Ingest and the link
// decoder; any broken invariant (ingest_fuzz_check.hpp) traps, so the fuzzer saves the input.
#include <cstdio>

#include "tests/experiments/twin/fuzz/ingest_fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string error = armtwin::experiments::twin::fuzz::check_ingest(data, size);
  if (!error.empty()) {
    std::fprintf(stderr, "ingest invariant broken: %s\n", error.c_str());
    __builtin_trap();
  }
  return 0;
}
