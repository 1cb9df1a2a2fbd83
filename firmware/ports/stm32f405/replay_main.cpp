// The replay program for QEMU: reads replay_in.atrc (record_format.hpp) from QEMU's working
// directory through semihosting, runs the node's drivers and fusion on it, and writes
// replay_out.bin (outputs, replayer.hpp) and replay_icount.bin (instructions per update).
#include <cstddef>
#include <cstdint>

#include "firmware/record/replayer.hpp"
#include "semihosting.hpp"
#include "semihosting_files.hpp"
#include "startup.hpp"
#include "tim2_counter.hpp"

namespace stm = armtwin::firmware::stm32;
namespace rec = armtwin::firmware::record;
using stm::FileSink;
using stm::FileSource;

int main() {
  return stm::run_on_files("replay", "replay_in.atrc", "replay_out.bin", "replay_icount.bin",
                           [](FileSource& src, FileSink& sink, FileSink* counts) {
                             return rec::run_replay(src, sink, counts,
                                                    armtwin::firmware::node::NodeParams{},
                                                    &stm::tim2_count);
                           });
}
