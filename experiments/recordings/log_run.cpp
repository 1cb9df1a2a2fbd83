#include "experiments/recordings/log_run.hpp"

#include "experiments/scoring/metrics.hpp"
#include "sim/io/text_io.hpp"

#include <cmath>
#include <cstdio>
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

RmsSplit in_deg(const AttitudeError& e) {
  return {e.total_rad * kRadToDeg, e.heading_rad * kRadToDeg, e.inclination_rad * kRadToDeg};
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

std::string log_name(const ImuLog& log) {
  return log.path.empty() ? std::string("(log in memory)") : log.path;
}

// Rows built in memory have not been through a reader's checks: the time steps are checked here.
// Returns the nominal period, the step between the first two rows; each update then uses its
// own time step.
double checked_nominal_step(const ImuLog& log) {
  const std::string name = log_name(log);
  const auto& rows = log.rows;
  if (rows.size() < 2) throw std::runtime_error(name + ": fewer than two rows");
  auto step_error = [&](const ImuLogSample& s, const std::string& why) {
    throw std::runtime_error(name + ":" + std::to_string(s.line) + ": " + why);
  };
  for (size_t k = 1; k < rows.size(); ++k) {
    const double dt = rows[k].t_s - rows[k - 1].t_s;
    if (!(dt > 0.0)) step_error(rows[k], "time does not increase");
    if (dt > kMaxLogStep_s) {
      step_error(rows[k], "time jumps by " + std::to_string(dt) +
                              " s from the previous row (at most " + std::to_string(kMaxLogStep_s) +
                              " s)");
    }
  }
  return rows[1].t_s - rows[0].t_s;
}

// Madgwick or VQF over the rows, scored where the row counts and the filter has an attitude.
template <typename Filter, typename Started>
RmsSplit score_rows(const ImuLog& log, Filter& filter, Started started, double dt_nominal,
                    LogTrace* trace) {
  SplitAccumulator acc;
  if (trace) *trace = LogTrace{};
  double t_prev = 0.0;
  bool first = true;
  for (const ImuLogSample& s : log.rows) {
    const double dt = first ? dt_nominal : s.t_s - t_prev;
    first = false;
    t_prev = s.t_s;
    filter.update(to_fusion(s.omega_S), to_fusion(s.f_S), to_fusion(s.m_S), static_cast<T>(dt),
                  s.has_mag);
    if (!(s.scored && s.has_reference && started(filter))) continue;
    const AttitudeError e = attitude_error(to_eigen(filter.quat_WS()), s.q_ref_WS);
    acc.add(e);
    if (trace) {
      trace->t_s.push_back(s.t_s);
      trace->err_before.push_back(in_deg(e));
      trace->err_after.push_back(in_deg(e));
    }
  }
  return acc.rms();
}

}  // namespace

RmsSplit mean_of(const std::vector<RmsSplit>& splits) {
  if (splits.empty()) return {};
  RmsSplit m;
  for (const auto& r : splits) {
    m.total_deg += r.total_deg;
    m.heading_deg += r.heading_deg;
    m.inclination_deg += r.inclination_deg;
  }
  const double n = static_cast<double>(splits.size());
  return {m.total_deg / n, m.heading_deg / n, m.inclination_deg / n};
}

const char* algorithm_name(LogAlgorithm a) {
  return fusion::algorithmName(a);
}

LogAlgorithm parse_algorithm(const std::string& name) {
  LogAlgorithm a = LogAlgorithm::kMahonyEkf;
  if (!fusion::parseAlgorithm(name.c_str(), a))
    throw std::runtime_error("algorithm '" + name +
                             "': expected mahony_ekf, mahony, madgwick or vqf");
  return a;
}

RmsSplit score_log_estimate(const ImuLog& log, const LogFilter& filter, LogTrace* trace) {
  switch (filter.algorithm) {
    case LogAlgorithm::kMahonyEkf:
    case LogAlgorithm::kMahony: {
      const bool after = filter.algorithm == LogAlgorithm::kMahonyEkf;
      const LogScore s = score_log(log, filter.mahony_ekf, trace);
      if (trace && !after) trace->err_after = trace->err_before;
      if (trace && after) trace->err_before = trace->err_after;
      return after ? s.after : s.before;
    }
    case LogAlgorithm::kMadgwick: {
      const double dt = checked_nominal_step(log);
      fusion::Madgwick<T> f(filter.madgwick, static_cast<T>(dt));
      return score_rows(
          log, f, [](const fusion::Madgwick<T>& m) { return m.getState().initialised; }, dt, trace);
    }
    case LogAlgorithm::kVqf: {
      const double dt = checked_nominal_step(log);
      fusion::Vqf<T> f(filter.vqf, static_cast<T>(dt));
      return score_rows(
          log, f, [](const fusion::Vqf<T>&) { return true; }, dt, trace);
    }
  }
  return {};
}

LogFusionParams broad_benchmark_mahony() {
  LogFusionParams p = fusion::paperMahonyEkfParams<T>();
  p.mahony.kp = T(0.74);
  p.mahony.ki = T(0.0012);
  p.mahony.accel_min_mps2 = T(1e-3);
  p.mahony.accel_max_mps2 = T(1e6);
  p.mahony.mag_min_uT = T(1e-3);
  p.mahony.mag_max_uT = T(1e6);
  return p;
}

LogScore score_log(const ImuLog& log, const LogFusionParams& params, LogTrace* trace,
                   const std::string& series_csv) {
  const std::string name = log_name(log);
  const auto& rows = log.rows;
  const double dt_nominal = checked_nominal_step(log);
  fusion::MahonyEkf<T> filter(params, static_cast<T>(dt_nominal));

  // Through a temporary file: an error further down leaves no half-written series behind.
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
  if (trace) *trace = LogTrace{};

  LogScore score;
  SplitAccumulator before, after;
  double t_prev = 0.0;
  for (const ImuLogSample& s : rows) {
    const double dt = score.samples == 0 ? dt_nominal : s.t_s - t_prev;
    t_prev = s.t_s;
    filter.update(to_fusion(s.omega_S), to_fusion(s.f_S), to_fusion(s.m_S), static_cast<T>(dt),
                  s.has_mag);
    ++score.samples;
    const Eigen::Quaterniond q_before = to_eigen(filter.quatBefore_WS());
    const Eigen::Quaterniond q_after = to_eigen(filter.quatAfter_WS());
    const bool counts = s.scored && s.has_reference && filter.initialised();
    if (counts) {
      ++score.scored;
      const AttitudeError e_before = attitude_error(q_before, s.q_ref_WS);
      const AttitudeError e_after = attitude_error(q_after, s.q_ref_WS);
      before.add(e_before);
      after.add(e_after);
      if (trace) {
        trace->t_s.push_back(s.t_s);
        trace->err_before.push_back(in_deg(e_before));
        trace->err_after.push_back(in_deg(e_after));
      }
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
  // A filter that never started would score nothing and look like a clean run.
  if (!filter.initialised()) {
    throw std::runtime_error(
        name + ": the filter never started: no row's accelerometer magnitude lies within [" +
        std::to_string(static_cast<double>(params.mahony.accel_min_mps2)) + ", " +
        std::to_string(static_cast<double>(params.mahony.accel_max_mps2)) +
        "] m/s^2 (an all-zero or wrongly scaled accelerometer?)");
  }
  if (series_file) series_file->commit();
  score.duration_s = t_prev - rows.front().t_s;
  score.before = before.rms();
  score.after = after.rms();
  return score;
}

LogScore run_log(const std::string& path, const ImuLogFormat& format, const LogFusionParams& params,
                 const std::string& series_csv) {
  return score_log(read_imu_log(path, format), params, nullptr, series_csv);
}

}  // namespace armtwin::experiments
