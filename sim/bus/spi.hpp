// SPI device interface the firmware's drivers talk to (one device per chip-select line).
#pragma once

#include <cstdint>

namespace armtwin::sim::bus {

class SpiDevice {
 public:
  virtual ~SpiDevice() = default;
  virtual void select() = 0;                   // chip select asserted (CS low)
  virtual uint8_t transfer(uint8_t mosi) = 0;  // one full-duplex byte; returns MISO
  virtual void deselect() = 0;                 // CS released
};

}  // namespace armtwin::sim::bus
