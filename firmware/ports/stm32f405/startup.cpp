// Vector table, reset handler and fault handlers of the STM32F405 images. Faults exit through
// semihosting with a distinctive code so a QEMU run ends instead of spinning (notes/platform.md);
// built with ARMTWIN_NO_SEMIHOSTING (real board without a debugger) they reset the chip instead.
#include <cstddef>
#include <cstdint>

#include "semihosting.hpp"
#include "startup.hpp"

extern "C" {
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void Reset_Handler();
}

namespace {

[[noreturn]] void fault_exit(int code, const char* what) {
#ifdef ARMTWIN_NO_SEMIHOSTING
  (void)code;
  (void)what;
  *reinterpret_cast<volatile uint32_t*>(0xE000ED0C) = 0x05FA0004;  // AIRCR.SYSRESETREQ
  for (;;) {
  }
#else
  armtwin::firmware::stm32::sh_write0(what);
  armtwin::firmware::stm32::sh_exit(code);
#endif
}

}  // namespace

extern "C" {

void NMI_Handler() {
  fault_exit(armtwin::firmware::stm32::kExitNmi, "fault: NMI\n");
}
void HardFault_Handler() {
  fault_exit(armtwin::firmware::stm32::kExitHardFault, "fault: HardFault\n");
}
void MemManage_Handler() {
  fault_exit(armtwin::firmware::stm32::kExitMemManage, "fault: MemManage\n");
}
void BusFault_Handler() {
  fault_exit(armtwin::firmware::stm32::kExitBusFault, "fault: BusFault\n");
}
void UsageFault_Handler() {
  fault_exit(armtwin::firmware::stm32::kExitUsageFault, "fault: UsageFault\n");
}
void Default_Handler() {
  fault_exit(armtwin::firmware::stm32::kExitUnexpectedIrq, "fault: unexpected interrupt\n");
}
void __cxa_pure_virtual() {
  fault_exit(armtwin::firmware::stm32::kExitPureVirtual, "fault: pure virtual call\n");
}

void Reset_Handler() {
  // FPU on before any float instruction: CPACR CP10 and CP11 full access.
  volatile uint32_t& cpacr = *reinterpret_cast<volatile uint32_t*>(0xE000ED88);
  cpacr = cpacr | (0xFu << 20);
  asm volatile("dsb\n isb" ::: "memory");
  // Fault exceptions of their own instead of escalating everything to HardFault.
  volatile uint32_t& shcsr = *reinterpret_cast<volatile uint32_t*>(0xE000ED24);
  shcsr = shcsr | (7u << 16);
  // Division by zero traps (UsageFault) rather than returning 0.
  volatile uint32_t& ccr = *reinterpret_cast<volatile uint32_t*>(0xE000ED14);
  ccr = ccr | (1u << 4);

  for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  for (auto f = __init_array_start; f < __init_array_end; ++f) (*f)();

  const int rc = main();
#ifdef ARMTWIN_NO_SEMIHOSTING
  (void)rc;
  for (;;) {
  }
#else
  armtwin::firmware::stm32::sh_exit(rc);
#endif
}

// Cortex-M4: 16 system entries then the STM32F405's 82 interrupts.
__attribute__((section(".isr_vector"), used)) void (*const g_vectors[16 + 82])() = {
    reinterpret_cast<void (*)()>(&_estack),
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMon
    nullptr,
    Default_Handler,  // PendSV
    Default_Handler,  // SysTick
    // IRQ 0..81
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
};

}  // extern "C"
