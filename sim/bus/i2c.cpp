#include "sim/bus/i2c.hpp"

#include <stdexcept>
#include <string>

namespace armtwin::sim::bus {

void I2cBus::attach(I2cDevice& dev) {
  if (find(dev.address7()) != nullptr) {
    throw std::invalid_argument("I2cBus::attach: address 0x" +
                                std::to_string(static_cast<int>(dev.address7())) +
                                " (decimal) is already taken");
  }
  devices_.push_back(&dev);
}

I2cDevice* I2cBus::find(uint8_t addr7) const {
  for (I2cDevice* d : devices_)
    if (d->address7() == (addr7 & 0x7F)) return d;
  return nullptr;
}

bool I2cBus::write(uint8_t addr7, const uint8_t* data, std::size_t n) {
  I2cDevice* d = find(addr7);
  return d != nullptr && d->write(data, n);
}

bool I2cBus::read(uint8_t addr7, uint8_t* data, std::size_t n) {
  I2cDevice* d = find(addr7);
  return d != nullptr && d->read(data, n);
}

}  // namespace armtwin::sim::bus
