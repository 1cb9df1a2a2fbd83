// HAL implementations that record what the chips return (around a real bus) and that replay a
// recorded block in place of the chips. Both follow record_format.hpp byte for byte.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/hal/hal.hpp"
#include "firmware/record/record_format.hpp"

namespace armtwin::firmware::record {

// The bytes of one block being recorded or replayed.
struct Block {
  uint8_t bytes[kMaxBlockBytes] = {};
  std::size_t n = 0;     // bytes held
  std::size_t pos = 0;   // replay read position
  bool overrun = false;  // recorder: block too small; replayer: ran past the recorded bytes

  void clear() {
    n = 0;
    pos = 0;
    overrun = false;
  }
  void put(const uint8_t* p, std::size_t k) {
    if (n + k > kMaxBlockBytes) {
      overrun = true;
      return;
    }
    std::memcpy(bytes + n, p, k);
    n += k;
  }
  bool take(uint8_t* p, std::size_t k) {
    if (pos + k > n) {
      overrun = true;
      if (p) std::memset(p, 0, k);
      return false;
    }
    if (p) std::memcpy(p, bytes + pos, k);
    pos += k;
    return true;
  }
  bool fully_consumed() const { return !overrun && pos == n; }
};

class RecordingSpi : public hal::Spi {
 public:
  RecordingSpi(hal::Spi& inner, Block& block) : inner_(inner), block_(block) {}
  void transaction(const uint8_t* tx, uint8_t* rx, std::size_t n) override {
    uint8_t tmp[64];
    uint8_t* dst = rx;
    if (!dst) dst = tmp;
    // Long transactions are split only for the recording copy, not on the bus.
    if (!rx && n > sizeof tmp) {
      inner_.transaction(tx, nullptr, n);
      uint8_t zeros[64] = {};
      for (std::size_t k = 0; k < n; k += sizeof zeros) {
        block_.put(zeros, n - k < sizeof zeros ? n - k : sizeof zeros);
      }
      return;
    }
    inner_.transaction(tx, dst, n);
    block_.put(dst, n);
  }

 private:
  hal::Spi& inner_;
  Block& block_;
};

class RecordingI2c : public hal::I2c {
 public:
  RecordingI2c(hal::I2c& inner, Block& block) : inner_(inner), block_(block) {}
  bool write(uint8_t a, const uint8_t* d, std::size_t n) override {
    const bool ack = inner_.write(a, d, n);
    const uint8_t b = ack ? 1 : 0;
    block_.put(&b, 1);
    return ack;
  }
  bool read(uint8_t a, uint8_t* d, std::size_t n) override {
    const bool ack = inner_.read(a, d, n);
    const uint8_t b = ack ? 1 : 0;
    block_.put(&b, 1);
    if (ack) block_.put(d, n);
    return ack;
  }

 private:
  hal::I2c& inner_;
  Block& block_;
};

class ReplaySpi : public hal::Spi {
 public:
  explicit ReplaySpi(Block& block) : block_(block) {}
  void transaction(const uint8_t*, uint8_t* rx, std::size_t n) override { block_.take(rx, n); }

 private:
  Block& block_;
};

class ReplayI2c : public hal::I2c {
 public:
  explicit ReplayI2c(Block& block) : block_(block) {}
  bool write(uint8_t, const uint8_t*, std::size_t) override {
    uint8_t ack = 0;
    return block_.take(&ack, 1) && ack == 1;
  }
  bool read(uint8_t, uint8_t* d, std::size_t n) override {
    uint8_t ack = 0;
    if (!block_.take(&ack, 1) || ack != 1) return false;
    return block_.take(d, n);
  }

 private:
  Block& block_;
};

// A clock driven by the scheduler: time is set per tick, delays are counted but take no time.
class TickClock : public hal::Clock {
 public:
  uint64_t micros() const override { return t_us_; }
  void delay_us(uint32_t us) override { delayed_us_ += us; }
  void set(uint64_t t_us) { t_us_ = t_us; }
  uint64_t delayed_us() const { return delayed_us_; }

 private:
  uint64_t t_us_ = 0;
  uint64_t delayed_us_ = 0;
};

}  // namespace armtwin::firmware::record
