// A register-level AK8975 on I2C (address 0x0C), driven by the chip model. docs/sensors.md lists
// the register map and what we do where the datasheet is silent.
#pragma once

#include "sim/bus/faults.hpp"
#include "sim/bus/i2c.hpp"
#include "sim/sensors/ak8975.hpp"
#include "sim/truth/truth_sample.hpp"

#include <array>
#include <cstdint>
#include <utility>

namespace armtwin::sim::bus {

using armtwin::sim::NodeTruth;

namespace ak8975_reg {
inline constexpr uint8_t kWia = 0x00, kInfo = 0x01, kSt1 = 0x02, kHxl = 0x03, kHzh = 0x08,
                         kSt2 = 0x09, kCntl = 0x0A, kRsv = 0x0B, kAstc = 0x0C, kTs1 = 0x0D,
                         kTs2 = 0x0E, kI2cDis = 0x0F, kAsax = 0x10, kAsaz = 0x12;
inline constexpr uint8_t kModePowerDown = 0x0, kModeSingle = 0x1, kModeSelfTest = 0x8,
                         kModeFuseRom = 0xF;
inline constexpr uint8_t kSt1Drdy = 0x01, kSt2Derr = 0x04, kSt2Hofl = 0x08, kAstcSelf = 0x40;
inline constexpr uint8_t kAddress = 0x0C;
}  // namespace ak8975_reg

class VirtualAk8975 : public I2cDevice {
 public:
  // `seed`: the node's seed (sensors::node_seed). Starts in power-down mode.
  VirtualAk8975(const sensors::Ak8975Params& p, uint64_t seed,
                uint8_t address7 = ak8975_reg::kAddress);

  void advance(const NodeTruth& truth, int64_t t_ns);  // simulated time moves on; conversions end

  uint8_t address7() const override { return address7_; }
  bool write(const uint8_t* data, std::size_t n) override;  // [reg, values...]; auto-increment
  bool read(uint8_t* data, std::size_t n) override;         // from the register pointer

  uint8_t peek(uint8_t reg) const;  // what a read would return, without side effects
  uint8_t mode() const { return mode_; }
  bool measuring() const { return measuring_; }
  int64_t now_ns() const { return now_ns_; }
  void power_cycle();  // back to power-on state (re-enables a disabled I2C interface)
  const sensors::Ak8975Model& model() const { return model_; }
  const sensors::Ak8975Sample& last_sample() const { return last_; }

  // Faults on this chip (faults.hpp): absent, stop and transient NACK a transaction, wrong_id
  // changes WIA, stuck, derr and hofl act on each measurement as it ends.
  void set_faults(ChipFaults faults) { faults_ = std::move(faults); }
  const ChipFaults& faults() const { return faults_; }

 private:
  static uint8_t next_pointer(uint8_t p);
  bool unanswered();  // this transaction NACKs by a fault (counted)
  void write_reg(uint8_t reg, uint8_t v);

  sensors::Ak8975Model model_;
  uint8_t address7_;
  uint8_t pointer_ = 0;
  uint8_t mode_ = ak8975_reg::kModePowerDown;
  uint8_t astc_ = 0;
  bool i2c_disabled_ = false;
  bool drdy_ = false, derr_ = false, hofl_ = false;
  std::array<uint8_t, 6> data_{};
  bool measuring_ = false;
  bool self_test_ = false;
  int64_t conversion_end_ns_ = 0;
  int64_t now_ns_ = 0;
  sensors::Ak8975Sample last_;
  ChipFaults faults_;
};

}  // namespace armtwin::sim::bus
