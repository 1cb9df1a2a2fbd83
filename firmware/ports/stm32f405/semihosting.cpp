#include "semihosting.hpp"

#include <cstring>

namespace armtwin::firmware::stm32 {

namespace {

constexpr uint32_t kSysOpen = 0x01;
constexpr uint32_t kSysClose = 0x02;
constexpr uint32_t kSysWrite0 = 0x04;
constexpr uint32_t kSysWrite = 0x05;
constexpr uint32_t kSysRead = 0x06;
constexpr uint32_t kSysExitExtended = 0x20;
constexpr uint32_t kAdpStoppedApplicationExit = 0x20026;

int32_t call(uint32_t op, const void* arg) {
  register uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return static_cast<int32_t>(r0);
}

}  // namespace

int32_t sh_open(const char* path, OpenMode mode) {
  const uint32_t args[3] = {reinterpret_cast<uint32_t>(path), static_cast<uint32_t>(mode),
                            static_cast<uint32_t>(std::strlen(path))};
  return call(kSysOpen, args);
}

void sh_close(int32_t fd) {
  const uint32_t args[1] = {static_cast<uint32_t>(fd)};
  call(kSysClose, args);
}

std::size_t sh_read(int32_t fd, uint8_t* p, std::size_t n) {
  const uint32_t args[3] = {static_cast<uint32_t>(fd), reinterpret_cast<uint32_t>(p),
                            static_cast<uint32_t>(n)};
  const int32_t not_read = call(kSysRead, args);  // returns the bytes NOT read
  if (not_read < 0 || static_cast<std::size_t>(not_read) > n) return 0;
  return n - static_cast<std::size_t>(not_read);
}

bool sh_write(int32_t fd, const uint8_t* p, std::size_t n) {
  const uint32_t args[3] = {static_cast<uint32_t>(fd), reinterpret_cast<uint32_t>(p),
                            static_cast<uint32_t>(n)};
  return call(kSysWrite, args) == 0;
}

void sh_write0(const char* s) {
  call(kSysWrite0, s);
}

void sh_exit(int code) {
  const uint32_t args[2] = {kAdpStoppedApplicationExit, static_cast<uint32_t>(code)};
  for (;;) call(kSysExitExtended, args);
}

}  // namespace armtwin::firmware::stm32
