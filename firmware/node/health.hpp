// A node's health: what failed, since when, and what the node did about it. Kept by NodeCore
// (chips, fusion) and the roles (the slave link), sent in the frames as the status word (the
// bits active now) and a fault-event count; the twin and the metrics print the bits by name.
// Plain fixed-size data: no heap, usable on the target.
#pragma once

#include <cstdint>

namespace armtwin::firmware::node {

// Bit index in the status word (1u << bit).
enum class HealthBit : uint8_t {
  kImuAbsent = 0,           // IMU gives no answer (WHO_AM_I 0x00/0xFF): no attitude
  kImuWrongId = 1,          // IMU WHO_AM_I is not 0x12: never used, no attitude
  kImuBusError = 2,         // a burst read came back all 0x00/0xFF after the retries
  kImuLost = 3,             // the IMU stopped answering mid-run: holding, reinitialising
  kImuStuck = 4,            // the same accel+gyro registers for HealthParams::imu_stuck_samples
  kAccSaturated = 5,        // an accelerometer axis at +-full scale
  kGyroSaturated = 6,       // a gyro axis at +-full scale
  kAccGated = 7,            // the accelerometer correction is off (saturated, near zero g, stuck)
  kMagAbsent = 8,           // AK8975 NACKs its address
  kMagWrongId = 9,          // AK8975 WIA is not 0x48
  kMagDataError = 10,       // ST2.DERR: sample dropped
  kMagOverflow = 11,        // ST2.HOFL: sample dropped
  kMagStuck = 12,           // the same HX/HY/HZ for HealthParams::mag_stuck_samples samples
  kMagBusError = 13,        // NACKs or DRDY timeouts during the measurement cycle
  kSlaveLinkLost = 14,      // (master) no slave Euler frame for HealthParams::slave_lost_us
  kSlaveLinkCrc = 15,       // (master) CRC errors or damaged frames on the slave link
  kResetSeen = 16,          // this node has booted before (the port's boot count > 0)
  kSlaveReset = 17,         // (master) the slave's clock and sync count started again
  kFusionGuard = 18,        // a non-finite input or filter state reset the filter
  kFallback6Axis = 19,      // running without the magnetometer
  kHolding = 20,            // no usable IMU sample: the last estimate is held
  kReinitialising = 21,     // the IMU is being reset and configured again
  kImuConfigMismatch = 22,  // the IMU's configuration did not read back as written
  kNoAttitude = 23,         // no estimate (the IMU never came up): angles in the frames invalid
  kCalibrationMotion = 24,  // the node turned during its zero-drift calibration
};
inline constexpr int kHealthBitCount = 25;

inline constexpr uint32_t health_mask(HealthBit b) {
  return 1u << static_cast<uint8_t>(b);
}

// Conditions, raised on every tick while they hold: in the status word while they do (and the
// tick after, so a frame every 2 ticks sees them). Every other bit is an event, kept in the
// word for HealthParams::hold_ticks after it last occurred.
inline constexpr uint32_t kHealthLevelMask =
    health_mask(HealthBit::kImuAbsent) | health_mask(HealthBit::kImuWrongId) |
    health_mask(HealthBit::kImuLost) | health_mask(HealthBit::kImuConfigMismatch) |
    health_mask(HealthBit::kMagAbsent) | health_mask(HealthBit::kMagWrongId) |
    health_mask(HealthBit::kSlaveLinkLost) | health_mask(HealthBit::kResetSeen) |
    health_mask(HealthBit::kFallback6Axis) | health_mask(HealthBit::kHolding) |
    health_mask(HealthBit::kReinitialising) | health_mask(HealthBit::kNoAttitude);
inline constexpr uint32_t kHealthLevelHoldTicks = 1;

// snake_case names (the JSON and the twin use them).
inline const char* health_bit_name(HealthBit b) {
  switch (b) {
    case HealthBit::kImuAbsent:
      return "imu_absent";
    case HealthBit::kImuWrongId:
      return "imu_wrong_id";
    case HealthBit::kImuBusError:
      return "imu_bus_error";
    case HealthBit::kImuLost:
      return "imu_lost";
    case HealthBit::kImuStuck:
      return "imu_stuck";
    case HealthBit::kAccSaturated:
      return "acc_saturated";
    case HealthBit::kGyroSaturated:
      return "gyro_saturated";
    case HealthBit::kAccGated:
      return "acc_gated";
    case HealthBit::kMagAbsent:
      return "mag_absent";
    case HealthBit::kMagWrongId:
      return "mag_wrong_id";
    case HealthBit::kMagDataError:
      return "mag_data_error";
    case HealthBit::kMagOverflow:
      return "mag_overflow";
    case HealthBit::kMagStuck:
      return "mag_stuck";
    case HealthBit::kMagBusError:
      return "mag_bus_error";
    case HealthBit::kSlaveLinkLost:
      return "slave_link_lost";
    case HealthBit::kSlaveLinkCrc:
      return "slave_link_crc";
    case HealthBit::kResetSeen:
      return "reset_seen";
    case HealthBit::kSlaveReset:
      return "slave_reset";
    case HealthBit::kFusionGuard:
      return "fusion_guard";
    case HealthBit::kFallback6Axis:
      return "fallback_6axis";
    case HealthBit::kHolding:
      return "holding";
    case HealthBit::kReinitialising:
      return "reinitialising";
    case HealthBit::kImuConfigMismatch:
      return "imu_config_mismatch";
    case HealthBit::kNoAttitude:
      return "no_attitude";
    case HealthBit::kCalibrationMotion:
      return "calibration_motion";
  }
  return "?";
}

// Name of bit i of a status word (nullptr for an unused bit).
inline const char* health_bit_name(int i) {
  return i >= 0 && i < kHealthBitCount ? health_bit_name(static_cast<HealthBit>(i)) : nullptr;
}

// What the node did about a fault (the last action for that bit).
enum class HealthAction : uint8_t {
  kNone = 0,
  kReport = 1,         // flagged only
  kCount = 2,          // counted, the sample dropped
  kRetry = 3,          // the transaction repeated (bounded)
  kFallback6Axis = 4,  // the filters run without the magnetometer
  kHold = 5,           // the last estimate held
  kReinitialise = 6,   // the chip reset and configured again
  kGate = 7,           // the accelerometer correction switched off for the sample
  kIgnore = 8,         // the sensor's samples not used
  kResetFilter = 9,    // the filter restarted from a safe state
  kResync = 10,        // the slave's clock estimate restarted
  kRecalibrate = 11,   // the zero-drift calibration started again
};

inline const char* health_action_name(HealthAction a) {
  switch (a) {
    case HealthAction::kNone:
      return "none";
    case HealthAction::kReport:
      return "report";
    case HealthAction::kCount:
      return "count";
    case HealthAction::kRetry:
      return "retry";
    case HealthAction::kFallback6Axis:
      return "fallback_6axis";
    case HealthAction::kHold:
      return "hold";
    case HealthAction::kReinitialise:
      return "reinitialise";
    case HealthAction::kGate:
      return "gate";
    case HealthAction::kIgnore:
      return "ignore";
    case HealthAction::kResetFilter:
      return "reset_filter";
    case HealthAction::kResync:
      return "resync";
    case HealthAction::kRecalibrate:
      return "recalibrate";
  }
  return "?";
}

// Thresholds (chosen in docs/firmware.md, "Health").
struct HealthParams {
  // An event stays in the status word this long after its last occurrence, so a 500 Hz frame
  // and a person watching see a single one [ticks].
  uint32_t hold_ticks = 1000;
  // Consecutive burst reads with identical accelerometer and gyro registers that mean stuck.
  // 0 switches the test off.
  uint32_t imu_stuck_samples = 50;
  // Consecutive magnetometer samples with identical HX, HY, HZ that mean stuck (0: off).
  uint32_t mag_stuck_samples = 20;
  // Repeats of a failed IMU burst read within one tick.
  uint32_t imu_read_retries = 2;
  // Consecutive ticks without a good IMU read before the IMU counts as lost (hold, reinit).
  uint32_t imu_lost_ticks = 20;
  // Between reinitialisation attempts of a lost or absent IMU [ticks].
  uint32_t imu_reinit_every_ticks = 500;
  // The accelerometer correction is gated off while |f| is below this (falling, or a chip
  // reading zeros) [g]; the same figure as Mahony's lower norm band, so a sample it gates is one
  // the filter's band rejects too.
  float acc_zero_g_max_g = 0.1f;
  // The magnetometer counts as lost after this long without a usable sample (it delivers one
  // every 10 ms): 6-axis fallback flagged, restarts every mag_reinit_every_ticks [us].
  uint32_t mag_lost_us = 100000;
  uint32_t mag_reinit_every_ticks = 1000;
  // Master: no slave Euler frame for this long means the link is lost [us].
  uint32_t slave_lost_us = 20000;
  // After the estimate was held this long, it is stale (the body kept moving): the filter
  // restarts from the next accelerometer and magnetometer samples instead of converging from it
  // at the correction gain's pace (0: never) [ticks].
  uint32_t reseed_after_hold_ticks = 100;
  // The zero-drift calibration takes the mean gyro reading as the bias, so the node must not
  // turn meanwhile (after a reset mid-run it may be moving). A mean above this on any axis cannot
  // be zero drift (the ICM-20602's zero-rate offset is +-1 deg/s, its drift 0.01 deg/s/K): the
  // node turned, and the period starts again. Motion whose mean stays below it (a tap, a tremor,
  // a swing that returns) leaves the bias within it (0: no test) [rad/s].
  float calibration_mean_max_rad_s = 0.0524f;  // 3 deg/s
  // Restarts before a moving calibration is accepted, flagged (the node must come up) [periods].
  uint32_t calibration_max_restarts = 10;
};

// One bit's history. Ticks are the node's 1 kHz tick numbers (0 before the loop runs).
struct BitHistory {
  uint32_t first_tick = 0;  // first occurrence since power-up
  uint32_t since_tick = 0;  // start of the current episode (occurrences <= hold_ticks apart)
  uint32_t last_tick = 0;   // last occurrence
  uint32_t count = 0;       // occurrences (ticks or samples it was raised in)
  HealthAction action = HealthAction::kNone;
  bool seen = false;
};

struct HealthCounters {
  uint32_t boots = 0;           // boots before this one (from the port)
  uint32_t imu_bus_errors = 0;  // failed burst reads (each retry counted)
  uint32_t imu_retries = 0;     // repeated burst reads
  uint32_t imu_reinit_attempts = 0;
  uint32_t imu_reinit_ok = 0;
  uint32_t imu_stuck_samples = 0;  // samples ignored as stuck
  uint32_t acc_saturated_samples = 0;
  uint32_t gyro_saturated_samples = 0;
  uint32_t acc_gated_samples = 0;  // fusion updates without the accelerometer correction
  uint32_t held_ticks = 0;         // ticks with the estimate held
  uint32_t mag_bus_errors = 0;
  uint32_t mag_timeouts = 0;
  uint32_t mag_data_errors = 0;  // DERR
  uint32_t mag_overflows = 0;    // HOFL
  uint32_t mag_stuck_samples = 0;
  uint32_t link_crc_errors = 0;   // master: slave-link CRC errors
  uint32_t link_timeouts = 0;     // master: episodes of a lost slave link
  uint32_t link_lost_frames = 0;  // master: sequence gaps on the slave link
  uint32_t slave_resets = 0;      // master: slave restarts seen
  uint32_t nonfinite_trips = 0;   // fusion guard resets
  uint32_t filter_reseeds = 0;    // filter restarts after a long hold (a stale estimate)
  uint32_t calibration_restarts = 0;  // zero-drift calibrations begun again (the node turned)
};

// Sum of the fault counters, saturated to 16 bits: the compact count the frames carry.
inline uint16_t fault_events(const HealthCounters& c) {
  const uint64_t s = uint64_t{c.imu_bus_errors} + c.imu_reinit_attempts + c.imu_stuck_samples +
                     c.acc_saturated_samples + c.gyro_saturated_samples + c.mag_bus_errors +
                     c.mag_timeouts + c.mag_data_errors + c.mag_overflows + c.mag_stuck_samples +
                     c.link_crc_errors + c.link_timeouts + c.link_lost_frames + c.slave_resets +
                     c.nonfinite_trips + c.calibration_restarts + c.boots;
  return s > 0xFFFF ? uint16_t{0xFFFF} : static_cast<uint16_t>(s);
}

class NodeHealth {
 public:
  explicit NodeHealth(const HealthParams& p = {}) : params_(p) {}

  // The fault occurred (or its condition held) on this tick; `action` is what the node did.
  // Out of line: called from many places, one copy keeps the image small.
  [[gnu::noinline]] void raise(HealthBit b, uint32_t tick, HealthAction action) {
    BitHistory& r = rec_[static_cast<uint8_t>(b)];
    if (!r.seen) {
      r.first_tick = tick;
      r.since_tick = tick;
    } else if (tick - r.last_tick > hold(static_cast<int>(b))) {
      r.since_tick = tick;
    }
    r.last_tick = tick;
    ++r.count;
    r.action = action;
    r.seen = true;
    latched_ |= health_mask(b);
  }

  // The status word at `tick`: each bit raised within its hold before it.
  uint32_t word(uint32_t tick) const {
    uint32_t w = 0;
    for (int i = 0; i < kHealthBitCount; ++i) {
      const BitHistory& r = rec_[i];
      if (r.seen && tick - r.last_tick <= hold(i)) w |= 1u << i;
    }
    return w;
  }
  // A bit's hold [ticks]: kHealthLevelHoldTicks for a condition, hold_ticks for an event.
  uint32_t hold(int bit) const {
    return (kHealthLevelMask >> bit) & 1u ? kHealthLevelHoldTicks : params_.hold_ticks;
  }
  bool active(HealthBit b, uint32_t tick) const { return (word(tick) & health_mask(b)) != 0; }
  // Every bit raised since power-up.
  uint32_t latched() const { return latched_; }
  const BitHistory& record(HealthBit b) const { return rec_[static_cast<uint8_t>(b)]; }
  HealthCounters& counters() { return counters_; }
  const HealthCounters& counters() const { return counters_; }
  const HealthParams& params() const { return params_; }

 private:
  HealthParams params_;
  BitHistory rec_[kHealthBitCount] = {};
  uint32_t latched_ = 0;
  HealthCounters counters_{};
};

}  // namespace armtwin::firmware::node
