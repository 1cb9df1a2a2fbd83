// Recorded IMU logs (CSV): time, gyro, accelerometer, magnetometer and an optional reference
// orientation and position. Column names, units, axes and the reference's world frame are
// configurable, so a log from another system (or the BROAD benchmark) runs through the same fusion
// and scoring. A log can be streamed row by row (ImuLogReader) or loaded whole (read_imu_log);
// BROAD's MATLAB files load through read_broad_mat (broad_mat.hpp), and read_trial picks by
// extension.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace armtwin::experiments {

struct ImuLogFormat {
  std::string time = "t_s";
  std::array<std::string, 3> gyro{"gyr_x", "gyr_y", "gyr_z"};
  std::array<std::string, 3> accel{"acc_x", "acc_y", "acc_z"};
  std::array<std::string, 3> mag{"mag_x", "mag_y", "mag_z"};  // empty names: no magnetometer
  std::array<std::string, 4> reference{"ref_qw", "ref_qx", "ref_qy",
                                       "ref_qz"};  // w x y z; empty: none
  // Reference position of the sensor in the reference's world; empty names: none.
  std::array<std::string, 3> position{"ref_px", "ref_py", "ref_pz"};
  // false: position columns absent from the header mean "no positions" (the BROAD default, so a
  // CSV without them still reads); true: a missing position column is an error (a format file
  // that names them sets this).
  bool position_required = false;
  std::string scored = "movement";  // 1 where a sample counts in the score; empty: all do
  // Multipliers from the log's units to ours: s, rad/s, m/s^2, uT, m.
  double time_to_s = 1.0, gyro_to_rad_s = 1.0, accel_to_mps2 = 1.0, mag_to_uT = 1.0;
  double position_to_m = 1.0;
  // S-frame axis i is sign * log axis index (e.g. {+1, 0}, {+1, 1}, {-1, 2}); a rotation.
  std::array<std::pair<int, int>, 3> axes{{{1, 0}, {1, 1}, {1, 2}}};
  bool reference_ned = false;  // reference rotates sensor vectors into NED instead of ENU

  bool has_mag() const { return !mag[0].empty(); }
  bool has_reference() const { return !reference[0].empty(); }
  bool has_position() const { return !position[0].empty(); }
};

// The BROAD trials' layout (experiments/data/README.md).
ImuLogFormat broad_format();

// Reads a format description (TOML, keys in docs/recordings.md); errors name file, line and key.
ImuLogFormat load_imu_log_format(const std::string& path);

struct ImuLogSample {
  int64_t line = 0;  // line in the file (CSV) or sample number from 1 (MAT), for messages
  double t_s = 0.0;
  Eigen::Vector3d omega_S = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d f_S = Eigen::Vector3d::Zero();      // [m/s^2]
  Eigen::Vector3d m_S = Eigen::Vector3d::Zero();      // [uT]
  bool has_mag = false;
  bool has_reference = false;  // false where the reference is absent or nan
  Eigen::Quaterniond q_ref_WS = Eigen::Quaterniond::Identity();  // in our W (ENU)
  bool has_position = false;                                     // false where absent or nan
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();             // [m] in our W (ENU)
  bool scored = true;
};

// The longest time step between two rows a log may have; a longer one is a corrupt time column.
inline constexpr double kMaxLogStep_s = 10.0;
// Physical bounds of a row, after the format's units (docs/recordings.md): an IMU samples at up to
// tens of kHz; MEMS gyros measure up to 4000 deg/s (70 rad/s), high-g accelerometers 400 g,
// magnetometers saturate below 5 mT; a motion-capture volume spans metres. A reading beyond five
// or more times those is a corrupt cell or a wrong unit.
inline constexpr double kMaxLogRate_hz = 100e3;      // rows per second over the whole log
inline constexpr double kMaxLogGyro_rad_s = 350.0;   // each axis (20,000 deg/s)
inline constexpr double kMaxLogAccel_mps2 = 1e4;     // each axis (1,000 g)
inline constexpr double kMaxLogMag_uT = 1e4;         // each axis (10 mT)
inline constexpr double kMaxLogPosition_m = 1e3;     // each axis
inline constexpr double kMinLogQuatNorm = 0.5;  // a reference quaternion's, before normalising
// One unit of a column ([units]) in s, rad/s, uT or m.
inline constexpr double kMinLogUnit = 1e-9;
inline constexpr double kMaxLogUnit = 1e9;

// Streams a log row by row; a malformed row throws with file, line and column name. Time must
// increase from row to row by at most kMaxLogStep_s.
class ImuLogReader {
 public:
  ImuLogReader(const std::string& path, const ImuLogFormat& format);
  ~ImuLogReader();
  ImuLogReader(const ImuLogReader&) = delete;
  ImuLogReader& operator=(const ImuLogReader&) = delete;
  bool next(ImuLogSample& out);

 private:
  [[noreturn]] void fail(const std::string& column, const std::string& why) const;
  std::string path_;
  ImuLogFormat format_;
  std::FILE* file_ = nullptr;
  int64_t line_no_ = 0;
  int64_t rows_ = 0;
  double t_prev_s_ = 0.0;
  std::string line_;
  std::vector<std::string_view> cells_;
  int col_time_ = -1, col_scored_ = -1;
  std::array<int, 3> col_gyro_{}, col_accel_{}, col_mag_{}, col_pos_{};
  std::array<int, 4> col_ref_{};
  std::vector<std::string> header_;
};

// A whole log in memory, in our units and frames.
struct ImuLog {
  std::string path;  // for messages; may be empty for a log built in memory
  std::vector<ImuLogSample> rows;
  double rate_hz = 0.0;       // rows per second: (rows - 1) / (t_last - t_first), or the file's own
  bool has_position = false;  // some row has a reference position
  bool has_reference = false;  // some row has a reference orientation
};

// Reads a CSV log whole; at least two rows. Errors as ImuLogReader's.
ImuLog read_imu_log(const std::string& path, const ImuLogFormat& format);

// A .csv (through `format`, BROAD's layout when null) or a BROAD .mat file (its own layout;
// `format` does not apply), chosen by the extension (either case). Anything else is an error.
ImuLog read_trial(const std::string& path, const ImuLogFormat* format = nullptr);

// The *.csv and *.mat files of a directory, sorted by name; an error if there are none.
std::vector<std::string> list_trials(const std::string& dir);

}  // namespace armtwin::experiments
