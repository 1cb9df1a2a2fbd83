// The raw sensor record: the exact bytes a node's drivers received from its chips, tick by tick,
// so the same driver and fusion code can be replayed elsewhere (the QEMU target) and must produce
// the same outputs. All integers little-endian.
//
//   file header, 8 bytes:  "ATRC" | u16 version (1) | u8 node (0 upper arm, 1 forearm) | u8 0
//   then blocks:           u8 kind | u32 tick | u16 n | n bytes
//     kind 'I' (0x49): power-up (driver init), tick = 0
//     kind 'T' (0x54): one 1 kHz tick, tick = index k (node time t = k * 1000 us)
//     kind 'E' (0x45): end of record, tick = number of 'T' blocks, n = 0
//   block bytes, in the order the drivers made their bus calls:
//     SPI transaction of n bytes  -> the n bytes clocked in on MISO
//     I2C write                   -> 1 byte: 1 = acknowledged, 0 = NACK
//     I2C read of n bytes         -> 1 byte ack (1/0), then the n bytes if acknowledged
#pragma once

#include <cstddef>
#include <cstdint>

namespace armtwin::firmware::record {

inline constexpr uint8_t kMagic[4] = {'A', 'T', 'R', 'C'};
inline constexpr uint16_t kVersion = 1;
inline constexpr std::size_t kFileHeaderBytes = 8;
inline constexpr std::size_t kBlockHeaderBytes = 7;
inline constexpr uint8_t kKindInit = 'I';
inline constexpr uint8_t kKindTick = 'T';
inline constexpr uint8_t kKindEnd = 'E';
inline constexpr std::size_t kMaxBlockBytes = 1024;  // a tick uses ~30 bytes; init ~40

inline void put_u16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline uint16_t get_u16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
inline uint32_t get_u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

inline void write_file_header(uint8_t* out, uint8_t node) {
  for (int i = 0; i < 4; ++i) out[i] = kMagic[i];
  put_u16(out + 4, kVersion);
  out[6] = node;
  out[7] = 0;
}
inline bool check_file_header(const uint8_t* in) {
  return in[0] == kMagic[0] && in[1] == kMagic[1] && in[2] == kMagic[2] && in[3] == kMagic[3] &&
         get_u16(in + 4) == kVersion;
}

}  // namespace armtwin::firmware::record
