// I2C device interface and a bus that routes transactions by 7-bit address.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace armtwin::sim::bus {

class I2cDevice {
 public:
  virtual ~I2cDevice() = default;
  virtual uint8_t address7() const = 0;
  virtual bool write(const uint8_t* data, std::size_t n) = 0;  // false = NACK
  virtual bool read(uint8_t* data, std::size_t n) = 0;         // false = NACK
};

class I2cBus {  // routes by 7-bit address; an absent address NACKs
 public:
  // The device must outlive the bus. Two devices on one address throw std::invalid_argument.
  void attach(I2cDevice& dev);
  bool write(uint8_t addr7, const uint8_t* data, std::size_t n);
  bool read(uint8_t addr7, uint8_t* data, std::size_t n);

 private:
  I2cDevice* find(uint8_t addr7) const;
  std::vector<I2cDevice*> devices_;
};

}  // namespace armtwin::sim::bus
