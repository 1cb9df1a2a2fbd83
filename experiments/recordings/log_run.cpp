#include "experiments/recordings/log_run.hpp"

#include "experiments/scoring/metrics.hpp"
#include "sim/io/text_io.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace armtwin::experiments {
namespace {

using T = fusion::Scalar;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

fusion::Vec3<T> to_fusion(const Eigen::Vector3d& v) {
  return v.cast<T>();
}

Eigen::Quaterniond to_eigen(const fusion::Quat<T>& q) {
  return Eigen::Quaterniond(static_cast<double>(q.w), static_cast<double>(q.x),
                            static_cast<double>(q.y), static_cast<double>(q.z));
}

struct SplitAccumulator {
  RunningStats total, heading, inclination;
  void add(const AttitudeError& e) {
    total.add(e.total_rad);
    heading.add(e.heading_rad);
    inclination.add(e.inclination_rad);
  }
  RmsSplit rms() const {
    return {total.rms() * kRadToDeg, heading.rms() * kRadToDeg, inclination.rms() * kRadToDeg};
  }
};

}  // namespace

LogFusionParams broad_benchmark_mahony() {
  LogFusionParams p;
  p.mahony.kp = T(0.74);
  p.mahony.ki = T(0.0012);
  p.mahony.accel_min_mps2 = T(1e-3);
  p.mahony.accel_max_mps2 = T(1e6);
  p.mahony.mag_min_uT = T(1e-3);
  p.mahony.mag_max_uT = T(1e6);
  return p;
}

LogScore run_log(const std::string& path, const ImuLogFormat& format, const LogFusionParams& params,
                 const std::string& series_csv) {
  // The nominal period from the first two rows; each update then uses its own time step.
  double dt_nominal = 0.0;
  {
    ImuLogReader probe(path, format);
    ImuLogSample a, b;
    if (!probe.next(a) || !probe.next(b)) throw std::runtime_error(path + ": fewer than two rows");
    dt_nominal = b.t_s - a.t_s;
    if (!(dt_nominal > 0.0)) throw std::runtime_error(path + ": time does not increase at line 3");
  }
  fusion::MahonyEkf<T> filter(params, static_cast<T>(dt_nominal));

  // Through a temporary file: a bad row further down leaves no half-written series behind.
  std::optional<sim::io::AtomicFile> series_file;
  std::FILE* series = nullptr;
  if (!series_csv.empty()) {
    series_file.emplace(series_csv);
    series = series_file->get();
    std::fputs(
        "t_s,scored,ref_qw,ref_qx,ref_qy,ref_qz,before_qw,before_qx,before_qy,before_qz,"
        "after_qw,after_qx,after_qy,after_qz\n",
        series);
  }

  ImuLogReader reader(path, format);
  ImuLogSample s;
  LogScore score;
  SplitAccumulator before, after;
  double t_prev = 0.0, t_first = 0.0;
  while (reader.next(s)) {
    if (score.samples == 0) t_first = s.t_s;
    const double dt = score.samples == 0 ? dt_nominal : s.t_s - t_prev;
    if (!(dt > 0.0)) {
      throw std::runtime_error(path + ":" + std::to_string(s.line) + ": column '" + format.time +
                               "': time does not increase");
    }
    t_prev = s.t_s;
    filter.update(to_fusion(s.omega_S), to_fusion(s.f_S), to_fusion(s.m_S), static_cast<T>(dt),
                  s.has_mag);
    ++score.samples;
    const Eigen::Quaterniond q_before = to_eigen(filter.quatBefore_WS());
    const Eigen::Quaterniond q_after = to_eigen(filter.quatAfter_WS());
    const bool counts = s.scored && s.has_reference && filter.initialised();
    if (counts) {
      ++score.scored;
      before.add(attitude_error(q_before, s.q_ref_WS));
      after.add(attitude_error(q_after, s.q_ref_WS));
    }
    if (series) {
      const auto& r = s.q_ref_WS;
      const double nan = std::nan("");
      std::fprintf(series, "%.6f,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                   s.t_s, counts ? 1 : 0, s.has_reference ? r.w() : nan,
                   s.has_reference ? r.x() : nan, s.has_reference ? r.y() : nan,
                   s.has_reference ? r.z() : nan, q_before.w(), q_before.x(), q_before.y(),
                   q_before.z(), q_after.w(), q_after.x(), q_after.y(), q_after.z());
    }
  }
  if (series_file) series_file->commit();
  score.duration_s = t_prev - t_first;
  score.before = before.rms();
  score.after = after.rms();
  return score;
}

}  // namespace armtwin::experiments
