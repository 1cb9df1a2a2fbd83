#include "experiments/recordings/imu_log.hpp"

#include "experiments/recordings/broad_mat.hpp"
#include "sim/io/text_io.hpp"
#include "sim/io/toml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace armtwin::experiments {
namespace {

using sim::io::Dimension;
using sim::io::parse_toml_file;
using sim::io::TableReader;

// Quaternion taking NED vectors to ENU: a half turn about (x + y)/sqrt 2.
const Eigen::Quaterniond kQ_EnuNed(0.0, std::sqrt(0.5), std::sqrt(0.5), 0.0);

// Shortest readable text of a number in a message.
std::string num_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

ImuLogFormat broad_format() {
  return ImuLogFormat{};
}

ImuLogFormat load_imu_log_format(const std::string& path) {
  const toml::table t = parse_toml_file(path);
  TableReader root(t, path, "");
  ImuLogFormat f;
  if (auto c = root.sub("columns")) {
    // An array of n column names; `optional` ones may be [] for "not in this log".
    auto names = [&](const char* key, auto& dst, bool optional) {
      std::vector<std::string> fallback(dst.begin(), dst.end());
      const auto v = c->strings(key, fallback);
      if (v.empty() && optional) {
        for (auto& d : dst) d.clear();
        return;
      }
      if (v.size() != dst.size())
        c->fail(key, "expected " + std::to_string(dst.size()) + " column names" +
                         (optional ? " (or [] for none)" : ""));
      for (size_t i = 0; i < dst.size(); ++i) dst[i] = v[i];
    };
    f.time = c->string("time", f.time);
    if (f.time.empty()) c->fail("time", "must name the time column");
    names("gyro", f.gyro, false);
    names("accel", f.accel, false);
    names("mag", f.mag, true);
    names("reference", f.reference, true);
    // Named in the file: the columns must then be there.
    f.position_required = c->has("position");
    names("position", f.position, true);
    f.scored = c->string("scored", f.scored);
    // A column holds one quantity: one named twice would silently feed two inputs the same data.
    std::vector<std::pair<std::string, const char*>> used{{f.time, "time"}};
    auto use = [&](const char* key, const auto& cols) {
      for (const auto& name : cols) {
        if (name.empty()) continue;
        for (const auto& [other, other_key] : used) {
          if (other != name) continue;
          // Blamed on a key the file gives (the other may be a default).
          const bool same = std::string(other_key) == key;
          const char* blamed = c->has(key) || !c->has(other_key) ? key : other_key;
          const char* also = blamed == key ? other_key : key;
          c->fail(blamed, "column '" + name + "' is named twice" +
                              (same ? std::string()
                                    : std::string(" (also in columns.") + also + ")") +
                              "; a column holds one quantity");
        }
        used.emplace_back(name, key);
      }
    };
    use("gyro", f.gyro);
    use("accel", f.accel);
    use("mag", f.mag);
    use("reference", f.reference);
    use("position", f.position);
    use("scored", std::array<std::string, 1>{f.scored});
    c->finish();
  }
  if (auto u = root.sub("units")) {
    // A unit is a positive, finite multiplier: zero would silently erase the column, a tiny or
    // huge one turn every reading into noise or overflow.
    auto unit = [&](const char* key, Dimension d) {
      const double v = u->quantity(key, d, 1.0);
      if (!(v > 0.0) || !std::isfinite(v))
        u->fail(key, "one unit of the column must be a positive quantity");
      if (v < kMinLogUnit || v > kMaxLogUnit)
        u->fail(key, "one unit of the column must lie within 1e-9 to 1e9 of s, rad/s, uT or m");
      return v;
    };
    f.time_to_s = unit("time", Dimension::kTime);
    f.gyro_to_rad_s = unit("gyro", Dimension::kAngularRate);
    f.accel_to_mps2 = u->choice("accel", {"m/s^2", "g"}, "m/s^2") == "g" ? 9.80665 : 1.0;
    f.mag_to_uT = unit("mag", Dimension::kMagneticField);
    f.position_to_m = unit("position", Dimension::kLength);
    u->finish();
  }
  if (auto fr = root.sub("frame")) {
    f.reference_ned = fr->choice("reference_world", {"ENU", "NED"}, "ENU") == "NED";
    const auto axes = fr->strings("axes", std::vector<std::string>{"+x", "+y", "+z"});
    if (axes.size() != 3) fr->fail("axes", "expected three of \"+x\", \"-y\", ...");
    Eigen::Matrix3d R_SL = Eigen::Matrix3d::Zero();  // log axes to S axes
    for (size_t i = 0; i < 3; ++i) {
      const std::string& v = axes[i];
      if (v.size() != 2 || (v[0] != '+' && v[0] != '-') || v[1] < 'x' || v[1] > 'z')
        fr->fail("axes", "element " + std::to_string(i) + " must be one of +x -x +y -y +z -z");
      f.axes[i] = {v[0] == '+' ? 1 : -1, v[1] - 'x'};
      R_SL(static_cast<int>(i), f.axes[i].second) = f.axes[i].first;
    }
    // Each log axis once, and right-handed: a reflection would flip the sense of rotation.
    const double det = R_SL.determinant();
    if (det == 0.0) fr->fail("axes", "each of x, y and z must appear exactly once");
    if (det < 0.0)
      fr->fail("axes", "the axes form a reflection (left-handed), not a rotation; flip one sign");
    fr->finish();
  }
  root.finish();
  return f;
}

ImuLogReader::ImuLogReader(const std::string& path, const ImuLogFormat& format)
    : path_(path), format_(format) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw std::runtime_error(path + ": cannot open the log");
  // A constructor that throws runs no destructor: close the file here if the header is rejected.
  struct CloseUnlessKept {
    std::FILE*& file;
    bool keep = false;
    ~CloseUnlessKept() {
      if (!keep) {
        std::fclose(file);
        file = nullptr;
      }
    }
  } guard{file_};
  if (!sim::io::read_line(file_, line_))
    throw std::runtime_error(path + ":1: empty file, expected a header row");
  line_no_ = 1;
  sim::io::split_csv(line_, cells_);
  for (auto c : cells_) header_.emplace_back(c);
  auto index = [&](const std::string& name) {
    for (size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == name) return static_cast<int>(i);
    return -1;
  };
  auto find = [&](const std::string& name) {
    const int i = index(name);
    if (i < 0) fail(name, "no such column in the header");
    return i;
  };
  col_time_ = find(format_.time);
  for (int i = 0; i < 3; ++i) col_gyro_[i] = find(format_.gyro[i]);
  for (int i = 0; i < 3; ++i) col_accel_[i] = find(format_.accel[i]);
  for (int i = 0; i < 3; ++i) col_mag_[i] = format_.has_mag() ? find(format_.mag[i]) : -1;
  for (int i = 0; i < 4; ++i)
    col_ref_[i] = format_.has_reference() ? find(format_.reference[i]) : -1;
  // Optional positions: all three columns or none.
  col_pos_ = {-1, -1, -1};
  if (format_.has_position()) {
    const bool any = index(format_.position[0]) >= 0 || index(format_.position[1]) >= 0 ||
                     index(format_.position[2]) >= 0;
    if (format_.position_required || any)
      for (int i = 0; i < 3; ++i) col_pos_[i] = find(format_.position[i]);
  }
  col_scored_ = format_.scored.empty() ? -1 : find(format_.scored);
  // A name the format reads must be one column: which of two the first match picks is a guess.
  std::vector<std::string> read{format_.time, format_.scored};
  for (const auto* group : {&format_.gyro, &format_.accel, &format_.mag, &format_.position})
    read.insert(read.end(), group->begin(), group->end());
  read.insert(read.end(), format_.reference.begin(), format_.reference.end());
  for (const std::string& name : read)
    if (!name.empty() && std::count(header_.begin(), header_.end(), name) > 1)
      fail(name, "appears more than once in the header");
  guard.keep = true;
}

ImuLogReader::~ImuLogReader() {
  if (file_) std::fclose(file_);
}

void ImuLogReader::fail(const std::string& column, const std::string& why) const {
  throw std::runtime_error(path_ + ":" + std::to_string(line_no_) + ": column '" + column +
                           "': " + why);
}

bool ImuLogReader::next(ImuLogSample& out) {
  do {
    if (!sim::io::read_line(file_, line_)) return false;
    ++line_no_;
  } while (line_.empty());
  sim::io::split_csv(line_, cells_);
  if (cells_.size() != header_.size()) {
    fail(header_.back(), "row has " + std::to_string(cells_.size()) + " cells, the header " +
                             std::to_string(header_.size()));
  }
  auto num = [&](int col) {
    const std::string_view c = cells_[static_cast<size_t>(col)];
    double v = 0.0;
    const auto [p, ec] = std::from_chars(c.data(), c.data() + c.size(), v);
    if (ec != std::errc() || p != c.data() + c.size())
      fail(header_[static_cast<size_t>(col)], "\"" + std::string(c) + "\" is not a number");
    return v;
  };
  // A finite number: gyro, accelerometer and time drive the filter and cannot be nan.
  auto finite = [&](int col, const char* what) {
    const double v = num(col);
    if (!std::isfinite(v))
      fail(header_[static_cast<size_t>(col)], std::string(what) + " values must be finite");
    return v;
  };
  out.line = line_no_;
  out.t_s = finite(col_time_, "time") * format_.time_to_s;
  if (!std::isfinite(out.t_s)) fail(format_.time, "time overflows in the unit conversion");
  if (rows_ > 0) {
    const double dt = out.t_s - t_prev_s_;
    if (!(dt > 0.0)) fail(format_.time, "time does not increase");
    if (dt > kMaxLogStep_s) {
      fail(format_.time, "time jumps by " + std::to_string(dt) +
                             " s from the previous row (at most " + std::to_string(kMaxLogStep_s) +
                             " s)");
    }
  }
  t_prev_s_ = out.t_s;
  ++rows_;
  Eigen::Vector3d g, a, m = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    g[i] = finite(col_gyro_[i], "gyroscope");
    a[i] = finite(col_accel_[i], "accelerometer");
    if (format_.has_mag()) m[i] = num(col_mag_[i]);
    if (col_pos_[0] >= 0) p[i] = num(col_pos_[i]);
  }
  for (int i = 0; i < 3; ++i) {
    const auto [sign, src] = format_.axes[static_cast<size_t>(i)];
    out.omega_S[i] = sign * g[src] * format_.gyro_to_rad_s;
    out.f_S[i] = sign * a[src] * format_.accel_to_mps2;
    out.m_S[i] = sign * m[src] * format_.mag_to_uT;
  }
  // A finite reading can overflow in the unit conversion (1e308 in g).
  for (int i = 0; i < 3; ++i) {
    const auto src = static_cast<size_t>(format_.axes[static_cast<size_t>(i)].second);
    if (!std::isfinite(out.omega_S[i]))
      fail(header_[static_cast<size_t>(col_gyro_[src])],
           "gyroscope value overflows in the unit conversion");
    if (!std::isfinite(out.f_S[i]))
      fail(header_[static_cast<size_t>(col_accel_[src])],
           "accelerometer value overflows in the unit conversion");
  }
  // Physical bounds (imu_log.hpp): a reading beyond them is a corrupt cell or a wrong unit.
  for (int i = 0; i < 3; ++i) {
    const auto src = static_cast<size_t>(format_.axes[static_cast<size_t>(i)].second);
    if (std::abs(out.omega_S[i]) > kMaxLogGyro_rad_s)
      fail(header_[static_cast<size_t>(col_gyro_[src])],
           "angular rate " + num_text(out.omega_S[i]) + " rad/s beyond +-" +
               num_text(kMaxLogGyro_rad_s) + " rad/s (a wrong units.gyro?)");
    if (std::abs(out.f_S[i]) > kMaxLogAccel_mps2)
      fail(header_[static_cast<size_t>(col_accel_[src])],
           "specific force " + num_text(out.f_S[i]) + " m/s^2 beyond +-" +
               num_text(kMaxLogAccel_mps2) + " m/s^2 (a wrong units.accel?)");
    // nan is "no magnetometer on this row"; anything else must be a reading.
    if (format_.has_mag() && !std::isnan(out.m_S[i]) && !(std::abs(out.m_S[i]) <= kMaxLogMag_uT))
      fail(header_[static_cast<size_t>(col_mag_[src])],
           "magnetic field " + num_text(out.m_S[i]) + " uT beyond +-" +
               num_text(kMaxLogMag_uT) + " uT (nan for no reading; a wrong units.mag?)");
  }
  out.has_mag = format_.has_mag() && out.m_S.allFinite();
  out.has_reference = false;
  out.q_ref_WS = Eigen::Quaterniond::Identity();
  if (format_.has_reference()) {
    Eigen::Quaterniond q(num(col_ref_[0]), num(col_ref_[1]), num(col_ref_[2]), num(col_ref_[3]));
    const double norm = q.norm();  // infinite for huge finite components: unusable, as nan
    // nan or all zero: no reference on this row; any other is normalised, but one too short to
    // be a rotation rounded or scaled is a corrupt row, not a missing reference.
    if (q.coeffs().allFinite() && norm != 0.0 && !(norm > kMinLogQuatNorm))
      fail(header_[static_cast<size_t>(col_ref_[0])],
           "reference quaternion of norm " + num_text(norm) +
               ", too short to be a rotation (nan or all zero for no reference)");
    if (q.coeffs().allFinite() && norm > kMinLogQuatNorm && std::isfinite(norm)) {
      q.normalize();
      out.q_ref_WS = format_.reference_ned ? kQ_EnuNed * q : q;
      out.has_reference = true;
    }
  }
  // Checked after the unit and the frame: either can overflow a huge finite value.
  p *= format_.position_to_m;
  const Eigen::Vector3d p_W = format_.reference_ned ? Eigen::Vector3d(kQ_EnuNed * p) : p;
  out.has_position = col_pos_[0] >= 0 && p_W.allFinite();
  out.p_ref_W = out.has_position ? p_W : Eigen::Vector3d::Zero();
  if (out.has_position && !(p_W.lpNorm<Eigen::Infinity>() <= kMaxLogPosition_m))
    fail(header_[static_cast<size_t>(col_pos_[0])],
         "reference position beyond +-" + num_text(kMaxLogPosition_m) +
             " m (nan for no position; a wrong units.position?)");
  if (col_scored_ >= 0 && !std::isfinite(num(col_scored_)))
    fail(header_[static_cast<size_t>(col_scored_)],
         "the scored flag must be a finite number (0: not scored)");
  out.scored = col_scored_ < 0 || num(col_scored_) != 0.0;
  return true;
}

ImuLog read_imu_log(const std::string& path, const ImuLogFormat& format) {
  ImuLog log;
  log.path = path;
  ImuLogReader reader(path, format);
  ImuLogSample s;
  while (reader.next(s)) {
    log.has_reference = log.has_reference || s.has_reference;
    log.has_position = log.has_position || s.has_position;
    log.rows.push_back(s);
  }
  if (log.rows.size() < 2) throw std::runtime_error(path + ": fewer than two rows");
  log.rate_hz = static_cast<double>(log.rows.size() - 1) / (log.rows.back().t_s - log.rows[0].t_s);
  if (!(log.rate_hz <= kMaxLogRate_hz))
    throw std::runtime_error(path + ":" + std::to_string(log.rows.back().line) + ": column '" +
                             format.time + "': " + num_text(log.rate_hz) +
                             " rows per second on average, above " +
                             num_text(kMaxLogRate_hz) +
                             " (not an IMU's rate; a wrong units.time?)");
  return log;
}

ImuLog read_trial(const std::string& path, const ImuLogFormat* format) {
  const std::string ext = lower_extension(path);
  if (ext == ".csv") return read_imu_log(path, format ? *format : broad_format());
  if (ext == ".mat") return read_broad_mat(path);
  throw std::runtime_error(path + ": expected a .csv log or a BROAD .mat file, not '" + ext + "'");
}

std::vector<std::string> list_trials(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw std::runtime_error(dir + ": not a directory");
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = lower_extension(e.path().string());
    if (ext == ".csv" || ext == ".mat") out.push_back(e.path().string());
  }
  if (ec) throw std::runtime_error(dir + ": cannot list the directory: " + ec.message());
  if (out.empty()) throw std::runtime_error(dir + ": no trials (*.csv or *.mat files)");
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace armtwin::experiments
