// The node image: the same node program as the host port, on the register-level HAL. The role
// strap PB0 selects master (high) or slave (low); both roles are linked, so the size figure
// covers the complete firmware. A node whose IMU does not come up runs on without attitude
// (reinitialising it, its status word in every frame), as the host port does: under QEMU no chip
// is attached, and the slave's frames on USART2 must say imu_absent and no_attitude.
#include <cstdint>
#include <new>

#include "firmware/node/roles.hpp"
#include "startup.hpp"
#include "stm32_hal.hpp"
#include "tim2_counter.hpp"

namespace stm = armtwin::firmware::stm32;
namespace node = armtwin::firmware::node;

namespace {
stm::Spi1 g_spi;
stm::I2c1 g_i2c;
stm::Tim2Clock g_clock;
stm::Usart g_link(0x40004400);  // USART2: to the other node
stm::Usart g_host(0x40011000);  // USART1: to the ESP-01S
}  // namespace

extern "C" void USART1_IRQHandler() {
  g_host.on_interrupt();
}
extern "C" void USART2_IRQHandler() {
  g_link.on_interrupt();
}

int main() {
  g_clock.init();
  g_spi.init();
  g_i2c.init();
  g_link.init(0x20, 38);  // 16 MHz / 500,000 = 32 = 2.0 (mantissa 2, fraction 0)
  g_host.init(0x11, 37);  // 16 MHz / 921,600 = 17.36 -> 1.0625 (mantissa 1, fraction 1): 941 kbit/s
  const bool master = (stm::reg(0x40020400 + 0x10) & 1u) != 0;  // GPIOB IDR bit 0

  static node::NodeCore core(g_spi, g_i2c, g_clock, node::NodeParams{});
  static node::SlaveNode slave(core, g_link);
  static node::MasterNode master_node(core, g_link, g_host);
  const uint32_t boots_before = stm::count_boot();
  if (master) {
    master_node.power_up(boots_before);
  } else {
    slave.power_up(boots_before);
  }
  uint32_t tick = 0;
  uint64_t next_us = g_clock.micros();
  for (;;) {
    while (g_clock.micros() < next_us) {
    }
    const uint64_t t_us = next_us;
    next_us += 1000;
    if (master) {
      master_node.tick(tick, t_us);
    } else {
      slave.tick(tick, t_us);
    }
    ++tick;
  }
}
