// Runs one node's drivers and fusion on a recorded stream (record_format.hpp) and writes its
// outputs. The same function runs on the host and, under QEMU, on the STM32F405, so that the two
// output streams can be compared byte for byte.
//
// Output stream, little-endian:
//   header 8 bytes: "ATOU" | u16 version (1) | u8 imu status | u8 mag status
//   per running tick, 44 bytes: u32 tick | f32 rpy_before[3] | f32 rpy_after[3] | f32 q_before[4]
//   trailer 12 bytes: "ATEN" | u32 ticks replayed | u32 replay error (ReplayError)
// Instruction stream (target only): one u32 per running tick, the instructions of
// NodeCore::update() (the Mahony-EKF update) as counted by the port's counter.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/node/node_core.hpp"

namespace armtwin::firmware::record {

class ByteSource {
 public:
  // Up to n bytes into p; returns how many (0 at the end).
  virtual std::size_t read(uint8_t* p, std::size_t n) = 0;

 protected:
  ~ByteSource() = default;
};

class ByteSink {
 public:
  virtual void write(const uint8_t* p, std::size_t n) = 0;

 protected:
  ~ByteSink() = default;
};

enum class ReplayError : uint32_t {
  kOk = 0,
  kBadHeader = 1,  // not an "ATRC" version-1 file
  kBadBlock = 2,   // unknown kind, block too long, or the stream ended inside a block
  kMismatch = 3,   // the drivers asked for other bytes than the record holds
  kNoEnd = 4,      // no 'E' block
};

inline constexpr std::size_t kOutputHeaderBytes = 8;
inline constexpr std::size_t kOutputTickBytes = 44;
inline constexpr std::size_t kOutputTrailerBytes = 12;

// Counter read before and after NodeCore::update(); nullptr: no instruction stream.
using InstructionCounter = uint32_t (*)();

ReplayError run_replay(ByteSource& in, ByteSink& out, ByteSink* instructions,
                       const node::NodeParams& params, InstructionCounter counter);

}  // namespace armtwin::firmware::record
