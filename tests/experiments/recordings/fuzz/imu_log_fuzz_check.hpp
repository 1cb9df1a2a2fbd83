// What the `armtwin log` readers (experiments/recordings/imu_log.cpp: the format file and the CSV
// log) must do with any text, as one function shared by the libFuzzer target (clang, sanitizers)
// and the corpus replay in the normal suite (g++): either throw a std::runtime_error naming the
// file (the format file's errors are ConfigError: file, line and key), or return a log whose every
// row can go through the fusion.
//
// Input layout: a format file (TOML, keys in docs/recordings.md), a line "---", then the CSV log.
// Without a "---" line the whole input is the CSV, read with BROAD's layout.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>

#include "experiments/recordings/imu_log.hpp"
#include "sim/io/toml_reader.hpp"
#include "tests/support/fuzz_contract.hpp"
#include "tests/support/fuzz_files.hpp"

namespace armtwin::experiments::fuzz {

inline constexpr std::string_view kFormatSeparator = "---\n";
inline constexpr std::string_view kFormatSeparatorLine = "\n---\n";

// "" when the format is one the reader documents; else the first problem.
inline std::string check_format(const ImuLogFormat& f) {
  for (double unit : {f.time_to_s, f.gyro_to_rad_s, f.mag_to_uT, f.position_to_m})
    if (!(std::isfinite(unit) && unit > 0.0)) return "a unit multiplier is not finite and positive";
  if (f.accel_to_mps2 != 1.0 && f.accel_to_mps2 != 9.80665) return "accel unit neither m/s^2 nor g";
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const auto [sign, src] = f.axes[static_cast<std::size_t>(i)];
    if ((sign != 1 && sign != -1) || src < 0 || src > 2)
      return "an axis is not one of +-x, +-y, +-z";
    R(i, src) = sign;
  }
  if (R.determinant() != 1.0) return "the axes are not a rotation";
  return {};
}

// "" when every row is usable; else the first problem.
inline std::string check_log(const ImuLog& log) {
  if (log.rows.size() < 2) return "fewer than two rows";
  if (!(std::isfinite(log.rate_hz) && log.rate_hz > 0.0)) return "rate not finite and positive";
  bool any_reference = false, any_position = false;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const ImuLogSample& s = log.rows[i];
    const std::string row = "row " + std::to_string(i) + " (line " + std::to_string(s.line) + "): ";
    if (!std::isfinite(s.t_s)) return row + "time not finite";
    if (i > 0) {
      const ImuLogSample& p = log.rows[i - 1];
      if (!(s.t_s > p.t_s) || s.t_s - p.t_s > kMaxLogStep_s)
        return row + "time step outside (0, 10 s]";
      if (s.line <= p.line) return row + "line numbers do not increase";
    }
    if (!s.omega_S.allFinite()) return row + "gyro not finite";
    if (!s.f_S.allFinite()) return row + "accelerometer not finite";
    if (s.has_mag && !s.m_S.allFinite()) return row + "magnetometer marked valid but not finite";
    if (s.has_reference &&
        (!s.q_ref_WS.coeffs().allFinite() || std::abs(s.q_ref_WS.norm() - 1.0) > 1e-9))
      return row + "reference marked valid but not a unit quaternion";
    if (s.has_position && !s.p_ref_W.allFinite())
      return row + "position marked valid but not finite";
    any_reference = any_reference || s.has_reference;
    any_position = any_position || s.has_position;
  }
  if (any_reference != log.has_reference || any_position != log.has_position)
    return "the log's has_reference / has_position disagree with its rows";
  return {};
}

inline std::string exception_problem(const std::exception& e, const std::string& path) {
  if (std::string(e.what()).rfind(path + ":", 0) != 0)
    return std::string(typeid(e).name()) + " not naming " + path + ": " + e.what();
  return {};
}

inline std::string check_imu_log_contract(const uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string_view format_text, csv_text = text;
  bool has_format = false;
  if (text.substr(0, kFormatSeparator.size()) == kFormatSeparator) {
    has_format = true;
    csv_text = text.substr(kFormatSeparator.size());
  } else if (const auto at = text.find(kFormatSeparatorLine); at != std::string_view::npos) {
    has_format = true;
    format_text = text.substr(0, at + 1);
    csv_text = text.substr(at + 1 + kFormatSeparator.size());
  }
  const std::string format_path = test::fuzz_scratch_path("format.toml");
  const std::string csv_path = test::fuzz_scratch_path("log.csv");

  ImuLogFormat format = broad_format();
  if (has_format) {
    test::write_scratch(format_path, format_text.data(), format_text.size());
    try {
      format = load_imu_log_format(format_path);
    } catch (const sim::io::ConfigError& e) {
      if (e.file() != format_path) return "ConfigError names " + e.file() + ", not the format file";
      return exception_problem(e, format_path);
    } catch (const std::exception& e) {
      return std::string("format: threw ") + typeid(e).name() +
             " instead of ConfigError: " + e.what();
    } catch (...) {
      return "format: threw something that is not a std::exception";
    }
    const std::string bad = check_format(format);
    if (!bad.empty()) return "format accepted, but " + bad;
  }

  test::write_scratch(csv_path, csv_text.data(), csv_text.size());
  return test::reader_contract<std::runtime_error>(
      "std::runtime_error", "log", [&] { return read_imu_log(csv_path, format); },
      [&](const std::runtime_error& e) { return exception_problem(e, csv_path); }, check_log);
}

// Runs one input through load_imu_log_format and read_imu_log. Returns "" if both kept their
// contract and left no file open, else what broke.
inline std::string check_imu_log(const uint8_t* data, std::size_t size) {
  return test::closing_its_files([&] { return check_imu_log_contract(data, size); });
}

}  // namespace armtwin::experiments::fuzz
