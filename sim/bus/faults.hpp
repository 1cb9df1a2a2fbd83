// Faults injected into a virtual chip over a window of simulated time: what a real node meets on
// its board (a chip missing or of the wrong kind, bus errors, a chip that stops answering, frozen
// or clipped readings, the magnetometer's data-error and overflow flags). Each fault with a rate
// draws from its own seeded stream, and only while it is active, so the same scenario gives the
// same faults byte for byte. docs/faults.md lists what each does and how the firmware answers.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "sim/sensors/random.hpp"

namespace armtwin::sim::bus {

enum class ChipFaultKind : uint8_t {
  kAbsent = 0,        // no answer at all: SPI MISO floats high (0xFF), I2C NACKs, writes lost
  kWrongId = 1,       // WHO_AM_I / WIA reads ChipFault::id
  kTransient = 2,     // each transaction fails with probability rate: SPI reads 0xFF and loses
                      // its writes, I2C NACKs
  kStop = 3,          // as kAbsent, from the window's start on: a chip that stops answering
  kStuck = 4,         // the data registers keep the value they had at the window's start
  kDerr = 5,          // AK8975: a measurement ends with ST2.DERR, with probability rate
  kHofl = 6,          // AK8975: a measurement ends with ST2.HOFL, with probability rate
  kSaturateAcc = 7,   // ICM-20602: every accelerometer axis at full scale, the reading's sign
  kSaturateGyro = 8,  // ICM-20602: every gyro axis at full scale, the reading's sign
};
inline constexpr int kChipFaultKindCount = 9;

// snake_case names: the scenario's `kind` values and the keys of metrics.json.
const char* chip_fault_name(ChipFaultKind k);

inline constexpr int64_t kForever = std::numeric_limits<int64_t>::max();

struct ChipFault {
  ChipFaultKind kind = ChipFaultKind::kAbsent;
  int64_t start_ns = 0;  // active on [start_ns, stop_ns) of simulated (true) time
  int64_t stop_ns = kForever;
  double rate = 1.0;  // kTransient, kDerr, kHofl: probability per transaction/measurement
  uint8_t id = 0;     // kWrongId: the identity the chip reads
  bool active(int64_t t_ns) const { return t_ns >= start_ns && t_ns < stop_ns; }
};

// Stream ids of derive_seed(node_seed, kFaultStreamId, chip << 16 | fault index); never renumber.
inline constexpr uint64_t kFaultStreamId = 0xFA17;
enum class FaultChip : uint64_t { kIcm20602 = 1, kAk8975 = 2, kSlaveLink = 3, kHostLink = 4 };
inline uint64_t fault_seed(uint64_t node_seed, FaultChip chip, uint64_t index) {
  return sensors::derive_seed(node_seed, kFaultStreamId, static_cast<uint64_t>(chip) << 16 | index);
}

// One chip's faults, their draws and how often each kind changed what the bus saw.
class ChipFaults {
 public:
  ChipFaults() = default;
  // `node_seed`: sensors::node_seed(scenario seed, node); each fault draws from
  // fault_seed(node_seed, chip, its index).
  ChipFaults(std::vector<ChipFault> faults, uint64_t node_seed, FaultChip chip);

  bool empty() const { return faults_.empty(); }
  // A fault of kind k is active at t_ns (no draw, no count).
  bool active(ChipFaultKind k, int64_t t_ns) const;
  // The first active fault of kind k, or nullptr.
  const ChipFault* find(ChipFaultKind k, int64_t t_ns) const;
  // One opportunity for the active faults of kind k: each draws against its rate; true when one
  // hits (the hit is counted). Faults that are not active draw nothing.
  bool hit(ChipFaultKind k, int64_t t_ns);
  void count(ChipFaultKind k) { ++injected_[static_cast<int>(k)]; }
  // Times kind k changed what the bus saw (transactions unanswered or failed, identity reads,
  // samples frozen or clipped, measurements flagged).
  uint64_t injected(ChipFaultKind k) const { return injected_[static_cast<int>(k)]; }
  const std::vector<ChipFault>& faults() const { return faults_; }

 private:
  std::vector<ChipFault> faults_;
  std::vector<sensors::Rng> rng_;  // one stream per fault
  std::array<uint64_t, kChipFaultKindCount> injected_{};
};

}  // namespace armtwin::sim::bus
