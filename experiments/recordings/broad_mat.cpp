#include "experiments/recordings/broad_mat.hpp"

#include <matio.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

namespace armtwin::experiments {
namespace {

// matio reports through a global log function; keep its last words for our message, per thread,
// instead of letting it print to stderr.
thread_local std::string t_matio_message;

void capture_matio_log(int /*level*/, char* message) {
  if (!message) return;
  if (!t_matio_message.empty()) t_matio_message += "; ";
  t_matio_message += message;
}

void install_matio_log() {
  static const bool installed = [] {
    Mat_LogInitFunc("armtwin", capture_matio_log);
    return true;
  }();
  (void)installed;
}

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

const char* class_name(matio_classes c) {
  switch (c) {
    case MAT_C_CELL:
      return "a cell array";
    case MAT_C_STRUCT:
      return "a struct";
    case MAT_C_OBJECT:
      return "an object";
    case MAT_C_CHAR:
      return "a char array";
    case MAT_C_SPARSE:
      return "a sparse matrix";
    case MAT_C_FUNCTION:
      return "a function handle";
    case MAT_C_OPAQUE:
      return "an opaque object";
    default:
      return "an unsupported class";
  }
}

// One variable as a dense real matrix of doubles, column-major like MATLAB.
struct Matrix {
  size_t rows = 0, cols = 0;
  std::vector<double> values;
  double at(size_t r, size_t c) const { return values[r + rows * c]; }
};

class MatFile {
 public:
  explicit MatFile(const std::string& path) : path_(path) {
    install_matio_log();
    t_matio_message.clear();
    mat_.reset(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
    if (!mat_) fail("", "not a MAT file (or unreadable)");
    // matio takes some non-MAT files (an empty one) for a v4 file without variables.
    VarPtr first(Mat_VarReadNextInfo(mat_.get()));
    if (!first) fail("", "not a MAT file, or one without variables");
    Mat_Rewind(mat_.get());
  }

  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    std::string msg = path_ + ": ";
    if (!field.empty()) msg += "field '" + field + "': ";
    msg += why;
    if (!t_matio_message.empty()) msg += " (matio: " + t_matio_message + ")";
    throw std::runtime_error(msg);
  }

  Matrix read(const char* field) {
    t_matio_message.clear();
    VarPtr v(Mat_VarRead(mat_.get(), field));
    if (!v) fail(field, "missing from the file");
    if (v->isComplex) fail(field, "expected real numbers, found complex ones");
    if (v->rank != 2)
      fail(field, "expected a matrix, found " + std::to_string(v->rank) + " dimensions");
    Matrix m;
    m.rows = v->dims[0];
    m.cols = v->dims[1];
    const size_t n = m.rows * m.cols;
    if (n > 0 && !v->data) fail(field, "no data");
    m.values.resize(n);
    auto copy = [&](const auto* src) {
      for (size_t i = 0; i < n; ++i) m.values[i] = static_cast<double>(src[i]);
    };
    switch (v->data_type) {
      case MAT_T_DOUBLE:
        copy(static_cast<const double*>(v->data));
        break;
      case MAT_T_SINGLE:
        copy(static_cast<const float*>(v->data));
        break;
      case MAT_T_INT8:
        copy(static_cast<const int8_t*>(v->data));
        break;
      case MAT_T_UINT8:
        copy(static_cast<const uint8_t*>(v->data));
        break;
      case MAT_T_INT16:
        copy(static_cast<const int16_t*>(v->data));
        break;
      case MAT_T_UINT16:
        copy(static_cast<const uint16_t*>(v->data));
        break;
      case MAT_T_INT32:
        copy(static_cast<const int32_t*>(v->data));
        break;
      case MAT_T_UINT32:
        copy(static_cast<const uint32_t*>(v->data));
        break;
      case MAT_T_INT64:
        copy(static_cast<const int64_t*>(v->data));
        break;
      case MAT_T_UINT64:
        copy(static_cast<const uint64_t*>(v->data));
        break;
      default:
        fail(field, std::string("expected a numeric or logical matrix, found ") +
                        class_name(v->class_type));
    }
    return m;
  }

  // An N x cols matrix (N = expected_rows unless that is 0).
  Matrix read_columns(const char* field, size_t cols, size_t expected_rows) {
    Matrix m = read(field);
    if (m.cols != cols) {
      fail(field, "expected " + std::to_string(cols) + " columns (N x " + std::to_string(cols) +
                      "), found " + std::to_string(m.rows) + " x " + std::to_string(m.cols));
    }
    if (expected_rows > 0 && m.rows != expected_rows) {
      fail(field,
           std::to_string(m.rows) + " rows, but imu_gyr has " + std::to_string(expected_rows));
    }
    return m;
  }

 private:
  std::string path_;
  MatPtr mat_;
};

}  // namespace

ImuLog read_broad_mat(const std::string& path) {
  MatFile f(path);
  const Matrix gyr = f.read_columns("imu_gyr", 3, 0);
  const size_t n = gyr.rows;
  if (n < 2) f.fail("imu_gyr", "fewer than two rows");
  const Matrix acc = f.read_columns("imu_acc", 3, n);
  const Matrix mag = f.read_columns("imu_mag", 3, n);
  const Matrix quat = f.read_columns("opt_quat", 4, n);
  const Matrix pos = f.read_columns("opt_pos", 3, n);
  const Matrix movement = f.read("movement");
  if (!((movement.cols == 1 && movement.rows == n) || (movement.rows == 1 && movement.cols == n))) {
    f.fail("movement", "expected N x 1 with N = " + std::to_string(n) +
                           " (imu_gyr's rows), found " + std::to_string(movement.rows) + " x " +
                           std::to_string(movement.cols));
  }
  const Matrix rate = f.read("sampling_rate");
  if (rate.values.size() != 1) {
    f.fail("sampling_rate", "expected a scalar, found " + std::to_string(rate.rows) + " x " +
                                std::to_string(rate.cols));
  }
  const double rate_hz = rate.values[0];
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    f.fail("sampling_rate", "must be a positive number of Hz, found " + std::to_string(rate_hz));
  if (rate_hz > kMaxLogRate_hz)
    f.fail("sampling_rate", std::to_string(rate_hz) + " Hz is above " +
                                std::to_string(kMaxLogRate_hz) + " Hz (not an IMU's rate)");

  ImuLog log;
  log.path = path;
  log.rate_hz = rate_hz;
  log.rows.resize(n);
  for (size_t k = 0; k < n; ++k) {
    ImuLogSample& s = log.rows[k];
    s.line = static_cast<int64_t>(k) + 1;
    s.t_s = static_cast<double>(k) / rate_hz;
    for (int i = 0; i < 3; ++i) {
      s.omega_S[i] = gyr.at(k, static_cast<size_t>(i));
      s.f_S[i] = acc.at(k, static_cast<size_t>(i));
      s.m_S[i] = mag.at(k, static_cast<size_t>(i));
      s.p_ref_W[i] = pos.at(k, static_cast<size_t>(i));
    }
    if (!s.omega_S.allFinite())
      f.fail("imu_gyr", "row " + std::to_string(k + 1) + " is not finite");
    if (!s.f_S.allFinite()) f.fail("imu_acc", "row " + std::to_string(k + 1) + " is not finite");
    // The CSV reader's physical bounds (imu_log.hpp); nan is "none" for mag and position.
    const std::string row = "row " + std::to_string(k + 1) + ": ";
    if (!(s.omega_S.lpNorm<Eigen::Infinity>() <= kMaxLogGyro_rad_s))
      f.fail("imu_gyr", row + "beyond +-" + std::to_string(kMaxLogGyro_rad_s) + " rad/s");
    if (!(s.f_S.lpNorm<Eigen::Infinity>() <= kMaxLogAccel_mps2))
      f.fail("imu_acc", row + "beyond +-" + std::to_string(kMaxLogAccel_mps2) + " m/s^2");
    for (int i = 0; i < 3; ++i) {
      if (!std::isnan(s.m_S[i]) && !(std::abs(s.m_S[i]) <= kMaxLogMag_uT))
        f.fail("imu_mag", row + "beyond +-" + std::to_string(kMaxLogMag_uT) + " uT (nan: none)");
      if (!std::isnan(s.p_ref_W[i]) && !(std::abs(s.p_ref_W[i]) <= kMaxLogPosition_m))
        f.fail("opt_pos", row + "beyond +-" + std::to_string(kMaxLogPosition_m) + " m (nan: none)");
    }
    s.has_mag = s.m_S.allFinite();
    // The same rule as the CSV reader: nan or all zero means "no reference here", any other
    // quaternion is normalised unless too short to be a rotation.
    Eigen::Quaterniond q(quat.at(k, 0), quat.at(k, 1), quat.at(k, 2), quat.at(k, 3));
    const double norm = q.norm();
    if (q.coeffs().allFinite() && norm != 0.0 && !(norm > kMinLogQuatNorm))
      f.fail("opt_quat", row + "norm " + std::to_string(norm) +
                             ", too short to be a rotation (nan or all zero for no reference)");
    s.has_reference = q.coeffs().allFinite() && norm > kMinLogQuatNorm && std::isfinite(norm);
    s.q_ref_WS = s.has_reference ? q.normalized() : Eigen::Quaterniond::Identity();
    s.has_position = s.p_ref_W.allFinite();
    if (!s.has_position) s.p_ref_W.setZero();
    const double m = movement.values[k];
    if (std::isnan(m)) f.fail("movement", "row " + std::to_string(k + 1) + " is nan");
    s.scored = m != 0.0;
    log.has_reference = log.has_reference || s.has_reference;
    log.has_position = log.has_position || s.has_position;
  }
  return log;
}

}  // namespace armtwin::experiments
