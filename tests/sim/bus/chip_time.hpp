// A virtual chip's simulated time for the bus tests: moved on in whole milliseconds, the chip
// seeing `truth` held still throughout.
#pragma once

#include <cstdint>

#include "sim/truth/truth_sample.hpp"

namespace armtwin::sim::bus::testing {

template <typename Device>
struct ChipTime {
  explicit ChipTime(Device& d) : dev(d) {}
  Device& dev;
  NodeTruth truth;
  int64_t t_ns = 0;
  void run_ms(int ms) {
    for (int i = 0; i < ms; ++i) {
      t_ns += 1'000'000;
      dev.advance(truth, t_ns);
    }
  }
};

}  // namespace armtwin::sim::bus::testing
