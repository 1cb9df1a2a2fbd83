// libFuzzer target: arbitrary text through the Kalibr imu.yaml reader (kalibr_fuzz_check.hpp).
#include "tests/sim/sensors/fuzz/kalibr_fuzz_check.hpp"
#include "tests/support/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  return armtwin::test::fuzz_verdict("Kalibr imu.yaml reader",
                                     armtwin::sim::sensors::fuzz::check_kalibr_text(data, size));
}
