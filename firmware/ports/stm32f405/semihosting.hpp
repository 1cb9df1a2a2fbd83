// ARM semihosting (bkpt 0xAB) for the QEMU runs: file I/O on the host and the exit code.
// Only the calls the replay program needs; no newlib stdio, so nothing allocates.
#pragma once

#include <cstddef>
#include <cstdint>

namespace armtwin::firmware::stm32 {

enum class OpenMode : uint32_t { kReadBinary = 1, kWriteBinary = 5 };

int32_t sh_open(const char* path, OpenMode mode);  // handle, or -1
void sh_close(int32_t fd);
std::size_t sh_read(int32_t fd, uint8_t* p, std::size_t n);  // bytes read
bool sh_write(int32_t fd, const uint8_t* p, std::size_t n);  // all written
void sh_write0(const char* s);                               // to QEMU's console
[[noreturn]] void sh_exit(int code);                         // SYS_EXIT_EXTENDED

}  // namespace armtwin::firmware::stm32
