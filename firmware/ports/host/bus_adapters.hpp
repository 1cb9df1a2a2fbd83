// HAL adapters from the firmware's SPI/I2C interfaces to sim/bus's virtual devices.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/hal/hal.hpp"
#include "sim/bus/i2c.hpp"
#include "sim/bus/spi.hpp"

namespace armtwin::firmware::host {

// SPI HAL on one virtual device; without a device MISO floats high.
class HostSpi final : public hal::Spi {
 public:
  explicit HostSpi(sim::bus::SpiDevice* dev) : dev_(dev) {}
  void transaction(const uint8_t* tx, uint8_t* rx, std::size_t n) override {
    if (dev_) dev_->select();
    for (std::size_t i = 0; i < n; ++i) {
      const uint8_t b = dev_ ? dev_->transfer(tx ? tx[i] : 0) : 0xFF;
      if (rx) rx[i] = b;
    }
    if (dev_) dev_->deselect();
  }

 private:
  sim::bus::SpiDevice* dev_;
};

class HostI2c final : public hal::I2c {
 public:
  explicit HostI2c(sim::bus::I2cBus& bus) : bus_(bus) {}
  bool write(uint8_t a, const uint8_t* d, std::size_t n) override { return bus_.write(a, d, n); }
  bool read(uint8_t a, uint8_t* d, std::size_t n) override { return bus_.read(a, d, n); }

 private:
  sim::bus::I2cBus& bus_;
};

}  // namespace armtwin::firmware::host
