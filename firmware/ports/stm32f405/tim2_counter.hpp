// TIM2 as a free-running 32-bit counter. Under QEMU with -icount shift=0,sleep=off TIM2 is
// clocked at 1 GHz = one count per emulated instruction (notes/platform.md); on the real chip it
// counts APB1 timer clocks instead.
#pragma once

#include <cstdint>

namespace armtwin::firmware::stm32 {

inline volatile uint32_t& reg(uint32_t addr) {
  return *reinterpret_cast<volatile uint32_t*>(addr);
}

inline void tim2_start(uint32_t prescaler = 0) {
  reg(0x40023840) |= 1u;          // RCC_APB1ENR.TIM2EN (a no-op under QEMU)
  reg(0x40000000) = 0;            // CR1: stop
  reg(0x40000028) = prescaler;    // PSC
  reg(0x4000002C) = 0xFFFFFFFFu;  // ARR: full 32 bits
  reg(0x40000014) = 1u;           // EGR.UG: load PSC, clear CNT
  reg(0x40000000) = 1u;           // CR1.CEN
}

inline uint32_t tim2_count() {
  return reg(0x40000024);
}

}  // namespace armtwin::firmware::stm32
