// The filters' replay program for QEMU: reads filters_in.bin (filter_replay.hpp) from QEMU's
// working directory through semihosting, runs the four filters of filter_replay.hpp on it, and
// writes filters_out.bin (their attitudes) and filters_icount.bin (instructions per update of
// each).
#include <cstdint>
#include <new>

#include "filter_replay.hpp"
#include "semihosting.hpp"
#include "semihosting_files.hpp"
#include "startup.hpp"
#include "tim2_counter.hpp"

namespace stm = armtwin::firmware::stm32;
namespace flt = armtwin::firmware::filters;

namespace {

uint32_t count() {
  return stm::tim2_count();
}

// Large objects live in .bss, not on the stack.
alignas(stm::FileSource) uint8_t g_src_mem[sizeof(stm::FileSource)];
alignas(stm::FileSink) uint8_t g_out_mem[sizeof(stm::FileSink)];
alignas(stm::FileSink) uint8_t g_cnt_mem[sizeof(stm::FileSink)];

}  // namespace

int main() {
  stm::tim2_start();
  const int32_t in = stm::sh_open("filters_in.bin", stm::OpenMode::kReadBinary);
  const int32_t out = stm::sh_open("filters_out.bin", stm::OpenMode::kWriteBinary);
  const int32_t cnt = stm::sh_open("filters_icount.bin", stm::OpenMode::kWriteBinary);
  if (in < 0 || out < 0 || cnt < 0) {
    stm::sh_write0("filters: cannot open filters_in.bin / filters_out.bin / filters_icount.bin\n");
    return stm::kExitFileOpen;
  }
  auto* src = new (g_src_mem) stm::FileSource(in);
  auto* sink = new (g_out_mem) stm::FileSink(out);
  auto* counts = new (g_cnt_mem) stm::FileSink(cnt);
  const flt::FilterReplayError err = flt::run_filter_replay(*src, *sink, counts, &count);
  const bool ok = sink->flush() && counts->flush();
  stm::sh_close(in);
  stm::sh_close(out);
  stm::sh_close(cnt);
  if (!ok) return stm::kExitFileOpen;
  stm::sh_write0(err == flt::FilterReplayError::kOk ? "filters: ok\n" : "filters: error\n");
  return err == flt::FilterReplayError::kOk ? 0 : stm::kExitReplayBase + static_cast<int>(err);
}
