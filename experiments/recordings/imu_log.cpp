#include "experiments/recordings/imu_log.hpp"

#include "experiments/scenario/toml_reader.hpp"
#include "sim/io/text_io.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace armtwin::experiments {
namespace {

// Quaternion taking NED vectors to ENU: a half turn about (x + y)/sqrt 2.
const Eigen::Quaterniond kQ_EnuNed(0.0, std::sqrt(0.5), std::sqrt(0.5), 0.0);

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
    names("gyro", f.gyro, false);
    names("accel", f.accel, false);
    names("mag", f.mag, true);
    names("reference", f.reference, true);
    f.scored = c->string("scored", f.scored);
    c->finish();
  }
  if (auto u = root.sub("units")) {
    f.time_to_s = u->quantity("time", Dimension::kTime, 1.0);
    f.gyro_to_rad_s = u->quantity("gyro", Dimension::kAngularRate, 1.0);
    f.accel_to_mps2 = u->choice("accel", {"m/s^2", "g"}, "m/s^2") == "g" ? 9.80665 : 1.0;
    f.mag_to_uT = u->quantity("mag", Dimension::kMagneticField, 1.0);
    u->finish();
  }
  if (auto fr = root.sub("frame")) {
    f.reference_ned = fr->choice("reference_world", {"ENU", "NED"}, "ENU") == "NED";
    const auto axes = fr->strings("axes", std::vector<std::string>{"+x", "+y", "+z"});
    if (axes.size() != 3) fr->fail("axes", "expected three of \"+x\", \"-y\", ...");
    for (size_t i = 0; i < 3; ++i) {
      const std::string& v = axes[i];
      if (v.size() != 2 || (v[0] != '+' && v[0] != '-') || v[1] < 'x' || v[1] > 'z')
        fr->fail("axes", "element " + std::to_string(i) + " must be one of +x -x +y -y +z -z");
      f.axes[i] = {v[0] == '+' ? 1 : -1, v[1] - 'x'};
    }
    fr->finish();
  }
  root.finish();
  return f;
}

ImuLogReader::ImuLogReader(const std::string& path, const ImuLogFormat& format)
    : path_(path), format_(format) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw std::runtime_error(path + ": cannot open the log");
  if (!sim::io::read_line(file_, line_))
    throw std::runtime_error(path + ":1: empty file, expected a header row");
  line_no_ = 1;
  sim::io::split_csv(line_, cells_);
  for (auto c : cells_) header_.emplace_back(c);
  auto find = [&](const std::string& name) {
    for (size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == name) return static_cast<int>(i);
    fail(name, "no such column in the header");
  };
  col_time_ = find(format_.time);
  for (int i = 0; i < 3; ++i) col_gyro_[i] = find(format_.gyro[i]);
  for (int i = 0; i < 3; ++i) col_accel_[i] = find(format_.accel[i]);
  for (int i = 0; i < 3; ++i) col_mag_[i] = format_.has_mag() ? find(format_.mag[i]) : -1;
  for (int i = 0; i < 4; ++i)
    col_ref_[i] = format_.has_reference() ? find(format_.reference[i]) : -1;
  col_scored_ = format_.scored.empty() ? -1 : find(format_.scored);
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
  out.line = line_no_;
  out.t_s = num(col_time_) * format_.time_to_s;
  Eigen::Vector3d g, a, m = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    g[i] = num(col_gyro_[i]);
    a[i] = num(col_accel_[i]);
    if (format_.has_mag()) m[i] = num(col_mag_[i]);
  }
  for (int i = 0; i < 3; ++i) {
    const auto [sign, src] = format_.axes[static_cast<size_t>(i)];
    out.omega_S[i] = sign * g[src] * format_.gyro_to_rad_s;
    out.f_S[i] = sign * a[src] * format_.accel_to_mps2;
    out.m_S[i] = sign * m[src] * format_.mag_to_uT;
  }
  if (!out.omega_S.allFinite() || !out.f_S.allFinite())
    fail(format_.gyro[0], "gyroscope and accelerometer values must be finite");
  out.has_mag = format_.has_mag() && out.m_S.allFinite();
  out.has_reference = false;
  if (format_.has_reference()) {
    Eigen::Quaterniond q(num(col_ref_[0]), num(col_ref_[1]), num(col_ref_[2]), num(col_ref_[3]));
    if (q.coeffs().allFinite() && q.norm() > 0.5) {
      q.normalize();
      out.q_ref_WS = format_.reference_ned ? kQ_EnuNed * q : q;
      out.has_reference = true;
    }
  }
  out.scored = col_scored_ < 0 || num(col_scored_) != 0.0;
  return true;
}

}  // namespace armtwin::experiments
