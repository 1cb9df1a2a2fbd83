// Buffered semihosting files as the record/replay byte streams (firmware/record/replayer.hpp),
// for the replay images that read their input from and write their outputs to QEMU's working
// directory (replay_main.cpp, filters_main.cpp), and the main() they share. 4 KB buffer each;
// objects this size belong in static storage, not on the 8 KB stack.
#pragma once

#include <cstddef>
#include <cstdint>

#include <new>

#include "firmware/record/replayer.hpp"
#include "semihosting.hpp"
#include "startup.hpp"
#include "tim2_counter.hpp"

namespace armtwin::firmware::stm32 {

class FileSource final : public record::ByteSource {
 public:
  explicit FileSource(int32_t fd) : fd_(fd) {}
  std::size_t read(uint8_t* p, std::size_t n) override {
    std::size_t done = 0;
    while (done < n) {
      if (pos_ == len_) {
        len_ = sh_read(fd_, buf_, sizeof buf_);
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

class FileSink final : public record::ByteSink {
 public:
  explicit FileSink(int32_t fd) : fd_(fd) {}
  void write(const uint8_t* p, std::size_t n) override {
    for (std::size_t i = 0; i < n; ++i) {
      if (len_ == sizeof buf_) flush();
      buf_[len_++] = p[i];
    }
  }
  // Writes what is buffered; false if this or an earlier write failed.
  bool flush() {
    const bool ok = len_ == 0 || sh_write(fd_, buf_, len_);
    ok_ = ok_ && ok;
    len_ = 0;
    return ok_;
  }

 private:
  int32_t fd_;
  uint8_t buf_[4096];
  std::size_t len_ = 0;
  bool ok_ = true;
};

// A replay image's main(): starts TIM2 (tim2_count, the instruction counter), opens in_path for
// reading and out_path, icount_path for writing in QEMU's working directory, runs
// run(source, sink, counts) on them (it returns its error enum, kOk = 0), closes them and
// writes "<name>: ok" or "<name>: error". Returns the image's exit code (startup.hpp): 0,
// kExitReplayBase + the error, or kExitFileOpen.
template <typename Run>
int run_on_files(const char* name, const char* in_path, const char* out_path,
                 const char* icount_path, Run run) {
  tim2_start();
  // Large objects live in .bss, not on the stack.
  alignas(FileSource) static uint8_t src_mem[sizeof(FileSource)];
  alignas(FileSink) static uint8_t out_mem[sizeof(FileSink)];
  alignas(FileSink) static uint8_t cnt_mem[sizeof(FileSink)];
  const int32_t in = sh_open(in_path, OpenMode::kReadBinary);
  const int32_t out = sh_open(out_path, OpenMode::kWriteBinary);
  const int32_t cnt = sh_open(icount_path, OpenMode::kWriteBinary);
  if (in < 0 || out < 0 || cnt < 0) {
    const char* parts[] = {name,  ": cannot open ", in_path, " / ", out_path,
                           " / ", icount_path,      "\n"};
    for (const char* part : parts) sh_write0(part);
    return kExitFileOpen;
  }
  auto* src = new (src_mem) FileSource(in);
  auto* sink = new (out_mem) FileSink(out);
  auto* counts = new (cnt_mem) FileSink(cnt);
  const auto err = run(*src, *sink, counts);
  const bool ok = sink->flush() && counts->flush();
  sh_close(in);
  sh_close(out);
  sh_close(cnt);
  if (!ok) return kExitFileOpen;
  const bool done = err == decltype(err)::kOk;
  sh_write0(name);
  sh_write0(done ? ": ok\n" : ": error\n");
  return done ? 0 : kExitReplayBase + static_cast<int>(err);
}

}  // namespace armtwin::firmware::stm32
