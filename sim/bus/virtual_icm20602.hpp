// A register-level ICM-20602 on SPI, driven by the chip model. docs/sensors.md lists the register
// map and what we do where the datasheet is silent.
#pragma once

#include "sim/bus/faults.hpp"
#include "sim/bus/spi.hpp"
#include "sim/sensors/icm20602.hpp"
#include "sim/truth/truth_sample.hpp"

#include <array>
#include <cstdint>
#include <utility>

namespace armtwin::sim::bus {

using armtwin::sim::NodeTruth;

namespace icm20602_reg {
inline constexpr uint8_t kSmplrtDiv = 0x19, kConfig = 0x1A, kGyroConfig = 0x1B, kAccelConfig = 0x1C,
                         kAccelConfig2 = 0x1D, kLpModeCfg = 0x1E, kFifoEn = 0x23, kIntPinCfg = 0x37,
                         kIntEnable = 0x38, kIntStatus = 0x3A, kAccelXoutH = 0x3B, kTempOutH = 0x41,
                         kGyroXoutH = 0x43, kGyroZoutL = 0x48, kSignalPathReset = 0x68,
                         kAccelIntelCtrl = 0x69, kUserCtrl = 0x6A, kPwrMgmt1 = 0x6B,
                         kPwrMgmt2 = 0x6C, kI2cIf = 0x70, kFifoCountH = 0x72, kFifoCountL = 0x73,
                         kFifoRW = 0x74, kWhoAmI = 0x75;
inline constexpr uint8_t kReadFlag = 0x80;
inline constexpr uint8_t kPwr1DeviceReset = 0x80, kPwr1Sleep = 0x40, kPwr1TempDis = 0x08;
inline constexpr uint8_t kPwrMgmt1Reset = 0x41;
}  // namespace icm20602_reg

class VirtualIcm20602 : public SpiDevice {
 public:
  // `seed`: the node's seed (sensors::node_seed). The registers start at their reset values
  // (asleep, +-250 dps, +-2 g, DLPF_CFG 0); p.config is not used.
  VirtualIcm20602(const sensors::Icm20602Params& p, uint64_t seed);

  void advance(const NodeTruth& truth, int64_t t_ns);  // simulated time moves on; the chip samples

  void select() override;
  uint8_t transfer(uint8_t mosi) override;
  void deselect() override;

  // What a read of `reg` would return now, without side effects (tests and debugging).
  uint8_t peek(uint8_t reg) const;
  bool in_reset() const { return in_reset_; }
  bool asleep() const { return (regs_[icm20602_reg::kPwrMgmt1] & icm20602_reg::kPwr1Sleep) != 0; }
  int64_t now_ns() const { return now_ns_; }
  const sensors::Icm20602Model& model() const { return model_; }
  // The sample now shown in the data registers (zeros until the first one after wake-up); under
  // kSaturate* its counts are the clipped ones.
  const sensors::Icm20602Sample& shown() const { return shown_; }

  // Faults on this chip (faults.hpp): absent, stop and transient act per SPI transaction (decided
  // at select()), wrong_id on WHO_AM_I, stuck and saturate_* on each new sample.
  void set_faults(ChipFaults faults) { faults_ = std::move(faults); }
  const ChipFaults& faults() const { return faults_; }
  // Power-on: registers at their reset values, asleep (a node that resets powers its chips off).
  void power_cycle();

 private:
  void reset_registers();
  void apply_config();
  uint8_t read_reg(uint8_t reg);
  void write_reg(uint8_t reg, uint8_t v);
  void show(const sensors::Icm20602Sample& s);
  void show_faulted(sensors::Icm20602Sample s);  // stuck and saturate_* applied, then show()

  sensors::Icm20602Params p_;
  sensors::Icm20602Model model_;
  std::array<uint8_t, 128> regs_{};
  sensors::Icm20602Sample shown_;
  int64_t now_ns_ = 0;
  bool in_reset_ = false;
  int64_t reset_until_ns_ = 0;
  bool selected_ = false;
  int byte_index_ = 0;
  bool reading_ = false;
  uint8_t addr_ = 0;
  bool pending_ = false;  // a sample arrived during a transaction; shown at deselect
  sensors::Icm20602Sample pending_sample_;
  ChipFaults faults_;
  bool silent_ = false;  // this transaction goes unanswered (absent, stop, transient)
};

}  // namespace armtwin::sim::bus
