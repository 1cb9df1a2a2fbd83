// Exit codes of the STM32F405 images under QEMU (semihosting SYS_EXIT_EXTENDED).
#pragma once

namespace armtwin::firmware::stm32 {

inline constexpr int kExitNmi = 101;
inline constexpr int kExitHardFault = 102;
inline constexpr int kExitMemManage = 103;
inline constexpr int kExitBusFault = 104;
inline constexpr int kExitUsageFault = 105;
inline constexpr int kExitUnexpectedIrq = 106;
inline constexpr int kExitPureVirtual = 107;
// The replay program: 0 = ok, 10 + ReplayError, 20 = a file could not be opened.
inline constexpr int kExitReplayBase = 10;
inline constexpr int kExitFileOpen = 20;

}  // namespace armtwin::firmware::stm32
