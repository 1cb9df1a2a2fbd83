// The hardware abstraction the drivers and the node program run on. Each port (host simulation,
// STM32F405, replay) implements these interfaces. No heap, no exceptions: errors are return values.
#pragma once

#include <cstddef>
#include <cstdint>

namespace armtwin::firmware::hal {

// One SPI peripheral with one chip-select line. A transaction asserts chip select, clocks n bytes
// out of tx (nullptr: 0x00) while storing what the device returns in rx (nullptr: dropped), then
// releases chip select.
class Spi {
 public:
  virtual void transaction(const uint8_t* tx, uint8_t* rx, std::size_t n) = 0;

 protected:
  ~Spi() = default;
};

// One I2C master. write/read are full transactions (start, 7-bit address, data, stop); false means
// the address or a data byte was not acknowledged, or the bus timed out.
class I2c {
 public:
  virtual bool write(uint8_t address7, const uint8_t* data, std::size_t n) = 0;
  virtual bool read(uint8_t address7, uint8_t* data, std::size_t n) = 0;

 protected:
  ~I2c() = default;
};

// A byte-stream UART. send queues as many bytes as the transmitter accepts and returns how many;
// receive copies up to max bytes that have arrived and returns how many. Neither blocks.
class Uart {
 public:
  virtual std::size_t send(const uint8_t* data, std::size_t n) = 0;
  virtual std::size_t receive(uint8_t* data, std::size_t max) = 0;

 protected:
  ~Uart() = default;
};

// Monotonic time since power-up and a busy wait.
class Clock {
 public:
  virtual uint64_t micros() const = 0;
  virtual void delay_us(uint32_t us) = 0;

 protected:
  ~Clock() = default;
};

// The interfaces are never deleted through a base pointer, so the destructors are protected and
// non-virtual: no deleting destructor, no operator delete pulled into the target image.

// Helpers for the usual register conventions.
inline bool i2c_write_reg(I2c& bus, uint8_t address7, uint8_t reg, uint8_t value) {
  const uint8_t data[2] = {reg, value};
  return bus.write(address7, data, 2);
}

inline bool i2c_read_regs(I2c& bus, uint8_t address7, uint8_t reg, uint8_t* out, std::size_t n) {
  return bus.write(address7, &reg, 1) && bus.read(address7, out, n);
}

}  // namespace armtwin::firmware::hal
