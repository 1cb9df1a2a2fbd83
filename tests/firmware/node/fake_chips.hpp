// Scripted chips for the node's fault tests: an ICM-20602 on SPI and an AK8975 on I2C whose
// register contents and faults the test sets directly, and a clock the test moves. The register
// behaviour is the part the drivers use (docs/firmware.md, "Drivers"), written from the register
// map in ../shared/notes/sensors.md, independent of sim/bus's chips.
#pragma once

#include <cstdint>
#include <cstring>

#include "firmware/hal/hal.hpp"

namespace armtwin::firmware::testing {

class FakeClock final : public hal::Clock {
 public:
  uint64_t micros() const override { return t_us; }
  void delay_us(uint32_t us) override { t_us += us; }
  uint64_t t_us = 0;
};

// ICM-20602: a reset takes reset_us (reads 0x00 meanwhile) and leaves PWR_MGMT_1 = 0x41; a burst
// from ACCEL_XOUT_H returns `raw` big-endian.
class FakeIcm final : public hal::Spi {
 public:
  explicit FakeIcm(const FakeClock& clock) : clock_(clock) { reset_registers(); }

  // Faults.
  bool present = true;      // false: MISO floats high (all 0xFF)
  bool dead = false;        // stopped answering: every byte 0x00
  int fail_bursts = 0;      // the next this many bursts read all 0x00
  uint8_t who_am_i = 0x12;  // WHO_AM_I's value
  uint64_t reset_us = 100000;

  int16_t raw[7] = {0, 0, 4096, 0, 0, 0, 0};  // ax ay az temp gx gy gz [counts]: level, at rest
  int bursts = 0;                             // burst reads answered (good or failed)
  int resets = 0;                             // DEVICE_RESET writes

  void transaction(const uint8_t* tx, uint8_t* rx, std::size_t n) override {
    if (!present || dead) {
      if (rx) std::memset(rx, present ? 0x00 : 0xFF, n);
      return;
    }
    const bool in_reset = clock_.t_us < reset_end_us_;
    const uint8_t reg = tx[0] & 0x7F;
    const bool read = (tx[0] & 0x80) != 0;
    if (read && reg == 0x3B && n == 15) {
      ++bursts;
      if (in_reset || fail_bursts > 0) {
        if (fail_bursts > 0) --fail_bursts;
        std::memset(rx, 0, n);
        return;
      }
      rx[0] = 0;
      for (int i = 0; i < 7; ++i) {
        const uint16_t v = static_cast<uint16_t>(raw[i]);
        rx[1 + 2 * i] = static_cast<uint8_t>(v >> 8);
        rx[2 + 2 * i] = static_cast<uint8_t>(v);
      }
      return;
    }
    if (read) {
      if (rx) {
        rx[0] = 0;
        for (std::size_t i = 1; i < n; ++i) rx[i] = in_reset ? 0x00 : value(reg + (i - 1));
      }
      return;
    }
    if (in_reset || n < 2) return;
    if (reg == 0x6B && (tx[1] & 0x80)) {
      ++resets;
      reset_registers();
      reset_end_us_ = clock_.t_us + reset_us;
      return;
    }
    regs_[reg] = tx[1];
  }

 private:
  uint8_t value(std::size_t reg) const {
    if (reg == 0x75) return who_am_i;
    return reg < sizeof regs_ ? regs_[reg] : 0;
  }
  void reset_registers() {
    std::memset(regs_, 0, sizeof regs_);
    regs_[0x6B] = 0x41;
  }
  const FakeClock& clock_;
  uint8_t regs_[128] = {};
  uint64_t reset_end_us_ = 0;
};

// AK8975 at 0x0C: WIA, fuse ROM (ASA = 128), single measurements that are ready at once,
// ST2 flags and data the test sets.
class FakeAk final : public hal::I2c {
 public:
  bool present = true;  // false: no acknowledge
  uint8_t wia = 0x48;
  int nack_next = 0;                 // the next this many transactions are not acknowledged
  bool derr = false, hofl = false;   // ST2 of every sample while set
  int16_t raw[3] = {100, 10, -120};  // HX HY HZ [counts]
  int samples = 0;                   // data reads answered

  bool write(uint8_t a, const uint8_t* d, std::size_t n) override {
    if (!ack(a)) return false;
    pointer_ = d[0];
    if (n >= 2 && d[0] == 0x0A) {
      mode_ = d[1];
      drdy_ = mode_ == 0x01;
    }
    return true;
  }
  bool read(uint8_t a, uint8_t* d, std::size_t n) override {
    if (!ack(a)) return false;
    for (std::size_t i = 0; i < n; ++i) d[i] = value(static_cast<uint8_t>(pointer_ + i));
    if (pointer_ == 0x03 && n == 7) {
      ++samples;
      drdy_ = false;
      mode_ = 0x00;
    }
    return true;
  }

 private:
  bool ack(uint8_t a) {
    if (a != 0x0C || !present) return false;
    if (nack_next > 0) {
      --nack_next;
      return false;
    }
    return true;
  }
  uint8_t value(uint8_t reg) const {
    switch (reg) {
      case 0x00:
        return wia;
      case 0x02:
        return drdy_ ? 0x01 : 0x00;
      case 0x03:
      case 0x05:
      case 0x07:
        return static_cast<uint8_t>(static_cast<uint16_t>(raw[(reg - 3) / 2]));
      case 0x04:
      case 0x06:
      case 0x08:
        return static_cast<uint8_t>(static_cast<uint16_t>(raw[(reg - 4) / 2]) >> 8);
      case 0x09:
        return static_cast<uint8_t>((derr ? 0x04 : 0) | (hofl ? 0x08 : 0));
      case 0x10:
      case 0x11:
      case 0x12:
        return mode_ == 0x0F ? 128 : 0;
      default:
        return 0;
    }
  }
  uint8_t pointer_ = 0;
  uint8_t mode_ = 0;
  bool drdy_ = false;
};

}  // namespace armtwin::firmware::testing
