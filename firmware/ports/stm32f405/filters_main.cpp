// The filters' replay program for QEMU: reads filters_in.bin (filter_replay.hpp) from QEMU's
// working directory through semihosting, runs the four filters of filter_replay.hpp on it, and
// writes filters_out.bin (their attitudes) and filters_icount.bin (instructions per update of
// each).
#include <cstdint>

#include "filter_replay.hpp"
#include "semihosting.hpp"
#include "semihosting_files.hpp"
#include "startup.hpp"
#include "tim2_counter.hpp"

namespace stm = armtwin::firmware::stm32;
namespace flt = armtwin::firmware::filters;

int main() {
  return stm::run_on_files("filters", "filters_in.bin", "filters_out.bin", "filters_icount.bin",
                           [](stm::FileSource& src, stm::FileSink& sink, stm::FileSink* counts) {
                             return flt::run_filter_replay(src, sink, counts, &stm::tim2_count);
                           });
}
