// libFuzzer target: arbitrary bytes, in fuzzed chunks, through the twin's Ingest and the link
// decoder (ingest_fuzz_check.hpp).
#include "tests/experiments/twin/fuzz/ingest_fuzz_check.hpp"
#include "tests/support/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return armtwin::test::fuzz_verdict("ingest", armtwin::experiments::twin::fuzz::check_ingest(data, size));
}
