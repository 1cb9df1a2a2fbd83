// AKM AK8975 3-axis magnetometer model: 0.3 uT/LSB, 13-bit signed, per-chip ASA sensitivity,
// noise, hard/soft iron of the board, mounting relative to the IMU axes, and magnetic dipoles
// (e.g. a motor or a tool) at positions in W that a scenario can move.
//
// Chain for one measurement (S = the node's IMU axes, M = the AK8975's own axes):
//   m_S      = truth.m_S + R_SW * sum_dipoles B_dip_W(p_WS_W, t)         ambient + disturbances
//   m'_S     = soft_iron * m_S + hard_iron_S                              board iron, in S
//   m_M      = R_SM^T m'_S                                                mounting (m_S = R_SM m_M)
//   raw      = clamp(round((m_M + noise) / (0.3 uT * adj)), -4096, 4095)  HOFL if clamped
// with adj = (ASA - 128) * 0.5 / 128 + 1 the chip's own sensitivity, which the fuse ROM records: a
// driver that multiplies raw by 0.3 uT * adj (the datasheet formula) gets m_M back.
#pragma once

#include "sim/sensors/random.hpp"
#include "sim/truth/truth_sample.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace armtwin::sim::sensors {

inline constexpr double kAk8975UtPerLsb = 0.3;
inline constexpr int kAk8975MaxCount = 4095;
inline constexpr int kAk8975MinCount = -4096;

// A magnetic dipole whose position and moment move piecewise-linearly between keyframes
// (held constant before the first and after the last).
struct MagneticDipole {
  struct Keyframe {
    double t_s = 0.0;                                    // time [s]
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();       // dipole position in W [m]
    Eigen::Vector3d moment_W = Eigen::Vector3d::Zero();  // dipole moment in W [A m^2]
  };
  std::vector<Keyframe> keys;    // sorted by t_s
  double min_distance_m = 0.01;  // closer than this the field is evaluated at this distance [m]
  // Flux density at p_W at time t_s, in W [uT]: B = mu0/(4 pi) (3 r^ (m.r^) - m) / |r|^3.
  Eigen::Vector3d field_W_uT(const Eigen::Vector3d& p_W, double t_s) const;
};

// Raw AK8975 axes to the IMU axes of an MPU-9150-style board: x and y swapped, z negated.
Eigen::Matrix3d mpu9150_mag_mounting();

struct Ak8975Params {
  double noise_sigma_uT = 0.3;  // white noise per measurement and axis, 1 sigma [uT] (about 1 LSB)
  std::array<uint8_t, 3> asa = {0xAD, 0xAF, 0xA3};  // fuse-ROM ASAX/Y/Z (fixed typical values)
  bool asa_random = false;  // draw ASA per chip instead: round(128 + asa_sigma N(0,1)), seeded
  double asa_sigma = 20.0;  // spread of the random ASA [LSB of ASA]
  Eigen::Vector3d hard_iron_S_uT = Eigen::Vector3d::Zero();   // board hard iron, in S [uT]
  Eigen::Matrix3d soft_iron_S = Eigen::Matrix3d::Identity();  // board soft iron, in S [-]
  Eigen::Matrix3d R_SM = mpu9150_mag_mounting();              // mounting: m_S = R_SM m_M [-]
  std::vector<MagneticDipole> dipoles;                        // disturbances near the arm
  double conversion_time_s = 7.3e-3;  // single measurement: CNTL write to DRDY [s]
  Eigen::Vector3d self_test_field_M_uT{3.0, -6.0, -180.0};  // internal self-test field, M axes [uT]
  uint8_t wia = 0x48;   // WIA value (override to test a wrong chip)
  uint8_t info = 0x00;  // INFO value (the datasheet gives none)

  struct Enable {
    bool noise = true;
    bool sensitivity = true;  // per-chip ASA sensitivity (off: adj = 1 and the fuse ROM reads 128)
    bool hard_iron = true;
    bool soft_iron = true;
    bool mounting = true;  // off: M axes = S axes
    bool dipoles = true;
    bool quantization = true;  // physical value = decoded counts (else the unrounded value)
    bool saturation = true;    // clamp at 13 bits and flag HOFL
  } enable;
};

struct Ak8975Sample {
  int64_t t_ns = 0;
  std::array<int16_t, 3> counts{};  // raw HX/HY/HZ as the chip outputs them (before ASA)
  bool overflow = false;            // HOFL
  Eigen::Vector3d m_M_uT = Eigen::Vector3d::Zero();  // decoded with ASA, chip axes [uT]
  Eigen::Vector3d m_S_uT = Eigen::Vector3d::Zero();  // the same mapped into S by R_SM [uT]
};

enum class AkTerm : uint64_t { kNoise = 1, kAsa = 2 };
inline constexpr uint64_t kAkChipId = 0x8975;

class Ak8975Model {
 public:
  // `seed` is the node's seed (node_seed(scenario_seed, node)).
  Ak8975Model(const Ak8975Params& p, uint64_t seed);

  // The field the chip's sensing elements see, in S [uT] (truth + dipoles + board iron).
  Eigen::Vector3d field_S_uT(const NodeTruth& truth, double t_s) const;
  // One conversion of the field at this truth; self_test replaces the field with the self-test one.
  Ak8975Sample measure(const NodeTruth& truth, int64_t t_ns, bool self_test = false);

  // Fuse-ROM values as the chip reports them, and the adjustment they stand for.
  const std::array<uint8_t, 3>& fuse_asa() const { return fuse_asa_; }
  Eigen::Vector3d adjustment() const;  // (ASA - 128) * 0.5 / 128 + 1 per axis

  const Ak8975Params& params() const { return p_; }
  const Rng& noise_stream() const { return rng_noise_; }
  void set_noise_stream(const Rng& r) { rng_noise_ = r; }

 private:
  Ak8975Params p_;
  std::array<uint8_t, 3> fuse_asa_{128, 128, 128};
  Rng rng_noise_;
};

}  // namespace armtwin::sim::sensors
