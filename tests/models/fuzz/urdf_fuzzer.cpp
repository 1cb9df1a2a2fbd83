// libFuzzer target: arbitrary text through the URDF reader (urdf_fuzz_check.hpp).
#include "tests/models/fuzz/urdf_fuzz_check.hpp"
#include "tests/support/fuzz_target.hpp"
#include "tests/support/urdfdom_fuzzing.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return armtwin::test::fuzz_verdict("URDF reader", armtwin::models::fuzz::check_urdf(data, size));
}
