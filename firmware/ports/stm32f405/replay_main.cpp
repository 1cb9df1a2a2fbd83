// The replay program for QEMU: reads replay_in.atrc (record_format.hpp) from QEMU's working
// directory through semihosting, runs the node's drivers and fusion on it, and writes
// replay_out.bin (outputs, replayer.hpp) and replay_icount.bin (instructions per update).
#include <cstddef>
#include <cstdint>
#include <new>

#include "firmware/record/replayer.hpp"
#include "semihosting.hpp"
#include "startup.hpp"
#include "tim2_counter.hpp"

namespace stm = armtwin::firmware::stm32;
namespace rec = armtwin::firmware::record;

namespace {

class FileSource final : public rec::ByteSource {
 public:
  explicit FileSource(int32_t fd) : fd_(fd) {}
  std::size_t read(uint8_t* p, std::size_t n) override {
    std::size_t done = 0;
    while (done < n) {
      if (pos_ == len_) {
        len_ = stm::sh_read(fd_, buf_, sizeof buf_);
        pos_ = 0;
        if (len_ == 0) break;
      }
      const std::size_t k = (n - done) < (len_ - pos_) ? (n - done) : (len_ - pos_);
      for (std::size_t i = 0; i < k; ++i) p[done + i] = buf_[pos_ + i];
      pos_ += k;
      done += k;
    }
    return done;
  }

 private:
  int32_t fd_;
  uint8_t buf_[4096];
  std::size_t pos_ = 0;
  std::size_t len_ = 0;
};

class FileSink final : public rec::ByteSink {
 public:
  explicit FileSink(int32_t fd) : fd_(fd) {}
  void write(const uint8_t* p, std::size_t n) override {
    for (std::size_t i = 0; i < n; ++i) {
      if (len_ == sizeof buf_) flush();
      buf_[len_++] = p[i];
    }
  }
  bool flush() {
    const bool ok = len_ == 0 || stm::sh_write(fd_, buf_, len_);
    ok_ = ok_ && ok;
    len_ = 0;
    return ok;
  }
  bool ok() const { return ok_; }

 private:
  int32_t fd_;
  uint8_t buf_[4096];
  std::size_t len_ = 0;
  bool ok_ = true;
};

uint32_t count() {
  return stm::tim2_count();
}

// Large objects live in .bss, not on the stack.
alignas(FileSource) uint8_t g_src_mem[sizeof(FileSource)];
alignas(FileSink) uint8_t g_out_mem[sizeof(FileSink)];
alignas(FileSink) uint8_t g_cnt_mem[sizeof(FileSink)];

}  // namespace

int main() {
  stm::tim2_start();
  const int32_t in = stm::sh_open("replay_in.atrc", stm::OpenMode::kReadBinary);
  const int32_t out = stm::sh_open("replay_out.bin", stm::OpenMode::kWriteBinary);
  const int32_t cnt = stm::sh_open("replay_icount.bin", stm::OpenMode::kWriteBinary);
  if (in < 0 || out < 0 || cnt < 0) {
    stm::sh_write0("replay: cannot open replay_in.atrc / replay_out.bin / replay_icount.bin\n");
    return stm::kExitFileOpen;
  }
  auto* src = new (g_src_mem) FileSource(in);
  auto* sink = new (g_out_mem) FileSink(out);
  auto* counts = new (g_cnt_mem) FileSink(cnt);
  const rec::ReplayError err =
      rec::run_replay(*src, *sink, counts, armtwin::firmware::node::NodeParams{}, &count);
  const bool ok = sink->flush() && counts->flush();
  stm::sh_close(in);
  stm::sh_close(out);
  stm::sh_close(cnt);
  if (!ok) return stm::kExitFileOpen;
  stm::sh_write0(err == rec::ReplayError::kOk ? "replay: ok\n" : "replay: error\n");
  return err == rec::ReplayError::kOk ? 0 : stm::kExitReplayBase + static_cast<int>(err);
}
