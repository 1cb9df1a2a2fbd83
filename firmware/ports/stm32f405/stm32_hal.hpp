// Register-level HAL of the STM32F405 node board (polled SPI1 and I2C1, interrupt-driven USARTs
// with fixed ring buffers, TIM2 time base). Pins: SPI1 PA5/PA6/PA7 with the ICM-20602's CS on
// PA4, I2C1 PB6/PB7 to the AK8975, USART2 PA2/PA3 to the other node, USART1 PA9/PA10 to the
// ESP-01S. Clocks: HSI as left by reset (RCC set-up is skipped: it spins under QEMU).
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/hal/hal.hpp"

namespace armtwin::firmware::stm32 {

// TIM2 counts per microsecond: timer clock / (PSC + 1). 16 MHz HSI, APB1 undivided.
inline constexpr uint32_t kTim2PrescalerForUs = 15;

// The node's boots since power-on, counted in RTC backup register 0 (kept through a reset, cleared
// with the backup domain at power-on): returns the count before this boot and stores it + 1.
uint32_t count_boot();

class Spi1 final : public hal::Spi {
 public:
  void init();
  void transaction(const uint8_t* tx, uint8_t* rx, std::size_t n) override;
};

class I2c1 final : public hal::I2c {
 public:
  void init();
  bool write(uint8_t address7, const uint8_t* data, std::size_t n) override;
  bool read(uint8_t address7, uint8_t* data, std::size_t n) override;

 private:
  bool start(uint8_t address_byte);
  void stop();
};

// A byte ring of fixed size (power of two), shared between an ISR and the main loop.
template <std::size_t N>
struct Ring {
  static_assert((N & (N - 1)) == 0, "power of two");
  uint8_t data[N];
  volatile uint32_t head = 0;  // written by the producer
  volatile uint32_t tail = 0;  // written by the consumer
  bool push(uint8_t b) {
    if (head - tail >= N) return false;
    data[head % N] = b;
    head = head + 1;
    return true;
  }
  bool pop(uint8_t& b) {
    if (head == tail) return false;
    b = data[tail % N];
    tail = tail + 1;
    return true;
  }
};

class Usart final : public hal::Uart {
 public:
  explicit Usart(uint32_t base) : base_(base) {}
  void init(uint32_t brr, uint32_t irq);
  std::size_t send(const uint8_t* data, std::size_t n) override;
  std::size_t receive(uint8_t* data, std::size_t max) override;
  void on_interrupt();  // called from the USART's IRQ handler

 private:
  uint32_t base_;
  Ring<256> tx_;
  Ring<256> rx_;
};

class Tim2Clock final : public hal::Clock {
 public:
  void init();
  uint64_t micros() const override;
  void delay_us(uint32_t us) override;

 private:
  mutable uint32_t last_ = 0;
  mutable uint64_t high_ = 0;
};

}  // namespace armtwin::firmware::stm32
