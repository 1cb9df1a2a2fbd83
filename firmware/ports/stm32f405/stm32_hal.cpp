#include "stm32_hal.hpp"

#include "tim2_counter.hpp"

namespace armtwin::firmware::stm32 {

namespace {
constexpr uint32_t kRcc = 0x40023800;
constexpr uint32_t kGpioA = 0x40020000;
constexpr uint32_t kGpioB = 0x40020400;
constexpr uint32_t kSpi1 = 0x40013000;
constexpr uint32_t kI2c1 = 0x40005400;
constexpr uint32_t kTimeoutLoops = 20000;  // bus polls before a transaction is abandoned

void gpio_af(uint32_t port, int pin, uint32_t af, bool open_drain = false) {
  reg(port + 0x00) = (reg(port + 0x00) & ~(3u << (2 * pin))) | (2u << (2 * pin));  // MODER = AF
  if (open_drain) reg(port + 0x04) |= 1u << pin;
  const uint32_t afr = port + (pin < 8 ? 0x20 : 0x24);
  const int sh = 4 * (pin % 8);
  reg(afr) = (reg(afr) & ~(0xFu << sh)) | (af << sh);
}

bool wait_set(uint32_t addr, uint32_t mask) {
  for (uint32_t i = 0; i < kTimeoutLoops; ++i) {
    if (reg(addr) & mask) return true;
  }
  return false;
}
}  // namespace

uint32_t count_boot() {
  reg(kRcc + 0x40) |= 1u << 28;  // RCC_APB1ENR.PWREN
  reg(0x40007000) |= 1u << 8;    // PWR_CR.DBP: write access to the backup domain
  volatile uint32_t& bkp0 = reg(0x40002850);  // RTC_BKP0R
  const uint32_t before = bkp0;
  bkp0 = before + 1;
  return before;
}

// --- SPI1, mode 3, 8 bit, f_PCLK / 16, software chip select on PA4 -----------------------------
void Spi1::init() {
  reg(kRcc + 0x30) |= 1u | 2u;   // AHB1ENR: GPIOA, GPIOB
  reg(kRcc + 0x44) |= 1u << 12;  // APB2ENR: SPI1
  gpio_af(kGpioA, 5, 5);
  gpio_af(kGpioA, 6, 5);
  gpio_af(kGpioA, 7, 5);
  reg(kGpioA + 0x00) = (reg(kGpioA + 0x00) & ~(3u << 8)) | (1u << 8);  // PA4 output
  reg(kGpioA + 0x18) = 1u << 4;                                        // CS high
  // CPHA | CPOL | MSTR | BR = /16 | SSI | SSM, then SPE.
  reg(kSpi1 + 0x00) = (1u << 0) | (1u << 1) | (1u << 2) | (3u << 3) | (1u << 8) | (1u << 9);
  reg(kSpi1 + 0x00) |= 1u << 6;
}

void Spi1::transaction(const uint8_t* tx, uint8_t* rx, std::size_t n) {
  reg(kGpioA + 0x18) = 1u << (4 + 16);  // CS low
  for (std::size_t i = 0; i < n; ++i) {
    wait_set(kSpi1 + 0x08, 1u << 1);  // TXE
    reg(kSpi1 + 0x0C) = tx ? tx[i] : 0;
    wait_set(kSpi1 + 0x08, 1u << 0);  // RXNE
    const uint8_t b = static_cast<uint8_t>(reg(kSpi1 + 0x0C));
    if (rx) rx[i] = b;
  }
  reg(kGpioA + 0x18) = 1u << 4;  // CS high
}

// --- I2C1, 100 kHz standard mode, polled with timeouts ----------------------------------------
void I2c1::init() {
  reg(kRcc + 0x30) |= 2u;        // GPIOB
  reg(kRcc + 0x40) |= 1u << 21;  // APB1ENR: I2C1
  gpio_af(kGpioB, 6, 4, true);
  gpio_af(kGpioB, 7, 4, true);
  reg(kI2c1 + 0x00) = 0;
  reg(kI2c1 + 0x04) = 16;  // CR2.FREQ = 16 MHz
  reg(kI2c1 + 0x1C) = 80;  // CCR: 16 MHz / (2 * 80) = 100 kHz
  reg(kI2c1 + 0x20) = 17;  // TRISE
  reg(kI2c1 + 0x00) = 1u;  // PE
}

bool I2c1::start(uint8_t address_byte) {
  reg(kI2c1 + 0x00) |= 1u << 8;                        // START
  if (!wait_set(kI2c1 + 0x14, 1u << 0)) return false;  // SB
  reg(kI2c1 + 0x10) = address_byte;
  for (uint32_t i = 0; i < kTimeoutLoops; ++i) {
    const uint32_t sr1 = reg(kI2c1 + 0x14);
    if (sr1 & (1u << 10)) {  // AF: no acknowledge
      reg(kI2c1 + 0x14) = sr1 & ~(1u << 10);
      return false;
    }
    if (sr1 & (1u << 1)) return true;  // ADDR
  }
  return false;
}

void I2c1::stop() {
  reg(kI2c1 + 0x00) |= 1u << 9;
}

bool I2c1::write(uint8_t address7, const uint8_t* data, std::size_t n) {
  if (!start(static_cast<uint8_t>(address7 << 1))) {
    stop();
    return false;
  }
  const uint32_t sr2 = reg(kI2c1 + 0x18);  // reading SR2 clears ADDR
  (void)sr2;
  for (std::size_t i = 0; i < n; ++i) {
    if (!wait_set(kI2c1 + 0x14, 1u << 7)) {  // TXE
      stop();
      return false;
    }
    reg(kI2c1 + 0x10) = data[i];
  }
  const bool ok = wait_set(kI2c1 + 0x14, 1u << 2);  // BTF
  stop();
  return ok;
}

bool I2c1::read(uint8_t address7, uint8_t* data, std::size_t n) {
  reg(kI2c1 + 0x00) |= 1u << 10;  // ACK
  if (!start(static_cast<uint8_t>((address7 << 1) | 1u))) {
    stop();
    return false;
  }
  if (n == 1) reg(kI2c1 + 0x00) &= ~(1u << 10);
  const uint32_t sr2 = reg(kI2c1 + 0x18);
  (void)sr2;
  for (std::size_t i = 0; i < n; ++i) {
    if (i + 1 == n) {
      reg(kI2c1 + 0x00) &= ~(1u << 10);  // NACK the last byte
      stop();
    }
    if (!wait_set(kI2c1 + 0x14, 1u << 6)) {  // RXNE
      stop();
      return false;
    }
    data[i] = static_cast<uint8_t>(reg(kI2c1 + 0x10));
  }
  return true;
}

// --- USART, 8N1, RXNE and TXE interrupts into fixed rings --------------------------------------
void Usart::init(uint32_t brr, uint32_t irq) {
  reg(base_ + 0x08) = brr;
  reg(base_ + 0x0C) = (1u << 13) | (1u << 3) | (1u << 2) | (1u << 5);  // UE TE RE RXNEIE
  reg(0xE000E100 + 4 * (irq / 32)) = 1u << (irq % 32);                 // NVIC ISER
}

std::size_t Usart::send(const uint8_t* data, std::size_t n) {
  std::size_t k = 0;
  while (k < n && tx_.push(data[k])) ++k;
  // Start the transmission here: bytes go into the data register while it is empty, the TXE
  // interrupt sends the rest as it empties. (QEMU's USART raises no TXE interrupt but is always
  // empty, so there every byte leaves here.) Interrupts are off meanwhile: the ring has one
  // consumer at a time, and CR1 one writer.
  __asm volatile("cpsid i" ::: "memory");
  uint8_t b;
  while ((reg(base_ + 0x00) & (1u << 7)) && tx_.pop(b)) reg(base_ + 0x04) = b;  // SR.TXE
  if (tx_.head != tx_.tail) reg(base_ + 0x0C) |= 1u << 7;  // TXEIE: the ISR drains the ring
  __asm volatile("cpsie i" ::: "memory");
  return k;
}

std::size_t Usart::receive(uint8_t* data, std::size_t max) {
  std::size_t k = 0;
  while (k < max && rx_.pop(data[k])) ++k;
  return k;
}

void Usart::on_interrupt() {
  const uint32_t sr = reg(base_ + 0x00);
  if (sr & (1u << 5)) rx_.push(static_cast<uint8_t>(reg(base_ + 0x04)));  // RXNE
  if ((sr & (1u << 7)) && (reg(base_ + 0x0C) & (1u << 7))) {             // TXE, TXEIE
    uint8_t b;
    if (tx_.pop(b)) {
      reg(base_ + 0x04) = b;
    } else {
      reg(base_ + 0x0C) &= ~(1u << 7);
    }
  }
}

// --- TIM2 time base: 1 us per count, extended to 64 bits ---------------------------------------
void Tim2Clock::init() {
  tim2_start(kTim2PrescalerForUs);
}

uint64_t Tim2Clock::micros() const {
  const uint32_t now = tim2_count();
  if (now < last_) high_ += uint64_t{1} << 32;
  last_ = now;
  return high_ | now;
}

void Tim2Clock::delay_us(uint32_t us) {
  const uint64_t end = micros() + us;
  while (micros() < end) {
  }
}

}  // namespace armtwin::firmware::stm32
