#include "experiments/realism/realism.hpp"

#include "experiments/realism/synthesis.hpp"
#include "experiments/runner/parallel.hpp"
#include "firmware/tools/fusion_file.hpp"
#include "sim/io/text_io.hpp"
#include "sim/sensors/kalibr_yaml.hpp"

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <stdexcept>

namespace armtwin::experiments::realism {
namespace fs = std::filesystem;
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Rest, as the IMU itself shows it (the reference's derivative carries the cameras' noise): the
// gyro reads below kRestRateRadS and the accelerometer within kRestAccelMps2 of g, for at least
// kMinRestS, with the reference present for the attitude.
constexpr double kRestRateRadS = 0.05;
constexpr double kRestAccelMps2 = 0.5;
constexpr double kMinRestS = 5.0;

std::vector<sim::sensors::RestSegment> rest_segments(const ImuLog& log) {
  std::vector<sim::sensors::RestSegment> out;
  const double dt = 1.0 / log.rate_hz;
  std::vector<const ImuLogSample*> run;
  auto close_run = [&] {
    if (run.size() * dt >= kMinRestS) {
      sim::sensors::RestSegment seg;
      seg.dt_s = dt;
      Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
      const Eigen::Quaterniond& q_first = run.front()->q_ref_WS;
      for (const ImuLogSample* s : run) {
        seg.omega_S.push_back(s->omega_S);
        seg.f_S.push_back(s->f_S);
        if (s->has_mag) seg.m_S.push_back(s->m_S);
        // Same hemisphere as the first before averaging.
        const double sign = s->q_ref_WS.dot(q_first) < 0.0 ? -1.0 : 1.0;
        q_sum += sign * s->q_ref_WS.coeffs();
      }
      seg.q_WS = Eigen::Quaterniond(q_sum.normalized());
      out.push_back(std::move(seg));
    }
    run.clear();
  };
  for (const ImuLogSample& s : log.rows) {
    const bool still = s.has_reference && s.omega_S.norm() < kRestRateRadS &&
                       std::abs(s.f_S.norm() - 9.80665) < kRestAccelMps2;
    if (still)
      run.push_back(&s);
    else
      close_run();
  }
  close_run();
  return out;
}

RmsSplit stddev_of(const std::vector<RmsSplit>& v, const RmsSplit& m) {
  if (v.size() < 2) return {};
  RmsSplit s;
  for (const auto& r : v) {
    s.total_deg += (r.total_deg - m.total_deg) * (r.total_deg - m.total_deg);
    s.heading_deg += (r.heading_deg - m.heading_deg) * (r.heading_deg - m.heading_deg);
    s.inclination_deg +=
        (r.inclination_deg - m.inclination_deg) * (r.inclination_deg - m.inclination_deg);
  }
  const double n = static_cast<double>(v.size() - 1);
  return {std::sqrt(s.total_deg / n), std::sqrt(s.heading_deg / n),
          std::sqrt(s.inclination_deg / n)};
}

// What a log does not identify is left out of the twin's chip rather than drawn from the
// datasheet: per-chip random scale and cross-axis errors (1 % of a 300 deg/s motion, rectified by
// coning, drifts the heading by tens of degrees where the real sensor does not), the temperature
// drift and the g-sensitivity. The least-squares map from derived to measured rate
// (DerivationCheck::gyro_map) is no substitute: the spline's smoothing and the reference's own
// frame bias it by several per cent on the fast trials.
void drop_unidentified_terms(sim::sensors::Icm20602Params& imu) {
  for (auto* e : {&imu.gyro, &imu.accel}) {
    e->scale_error_sigma = e->misalignment_sigma = 0.0;
    e->enable.temperature = false;
  }
  imu.gyro_g_sensitivity_sigma = 0.0;
}

// The twin's chips and world: the identified sensor as the file the chip models load (written
// beside the trial's outputs, or to a scratch file), with the fitted magnetometer offset and soft
// iron, and the fitted disturbances on a clock that starts with the trajectory.
SyntheticSetup synthetic_setup(const sim::sensors::SensorIdentification& id,
                               const DisturbanceFit& fit, const sim::RecordedTrajectory& traj,
                               const std::string& dir, const std::string& name) {
  const bool scratch = dir.empty();
  const std::string path =
      scratch ? (fs::temp_directory_path() /
                 ("armtwin_realism_" + std::to_string(::getpid()) + "_" + name + ".toml"))
                    .string()
              : dir + "/sensor.toml";
  sim::sensors::write_sensor_params(id, path);
  sim::sensors::SensorFile file = sim::sensors::load_sensor_file(path);
  if (scratch) {
    fs::remove(path);
  } else {
    sim::sensors::write_allan_csv(id, dir + "/allan.csv");
    // The same four figures for Kalibr and the tools that read its file, at the log's rate.
    sim::sensors::write_kalibr_imu_yaml(file.imu, id.rate_hz, dir + "/imu.yaml",
                                        "identified by armtwin realism from " + name +
                                            "\na 0 was not resolved by the rest data "
                                            "(sensor.toml gives its bound)");
  }
  SyntheticSetup s;
  s.imu = file.imu;
  s.mag = file.mag;
  s.mag.hard_iron_S_uT = fit.magnetometer_offset_S_uT();
  s.mag.soft_iron_S = fit.magnetometer_soft_iron_S();
  drop_unidentified_terms(s.imu);
  s.disturbances = fit.params(traj.segments().front().t_begin_s);
  s.ambient_field_W_uT = fit.ambient_field_W_uT();
  return s;
}

double ratio(double synthetic, double real) {
  return real > 0.0 ? synthetic / real : 0.0;
}

// Each filter's total error over time, every 5th scored row: t_s, one column per filter. The
// filters score the same rows once started; a filter that started later has a shorter trace, and
// the rows are cut to the shortest.
void write_traces(const std::string& path, const std::vector<FilterSetting>& filters,
                  const std::vector<LogTrace>& traces) {
  sim::io::AtomicFile f(path);
  std::fputs("t_s", f.get());
  for (const auto& fs : filters) std::fprintf(f.get(), ",%s_total_deg", fs.key.c_str());
  std::fputs("\n", f.get());
  size_t n = traces.empty() ? 0 : traces.front().t_s.size();
  for (const auto& t : traces) n = std::min(n, t.err_after.size());
  for (size_t i = 0; i < n; i += 5) {
    std::fprintf(f.get(), "%.4f", traces.front().t_s[i]);
    for (size_t k = 0; k < filters.size(); ++k) {
      const auto& e = traces[k].err_after;  // the filter's own estimate
      std::fprintf(f.get(), ",%.4f", e[i].total_deg);
    }
    std::fputs("\n", f.get());
  }
  f.commit();
}

TrialRealism run_trial(const std::string& path, const RealismOptions& o,
                       const std::vector<FilterSetting>& filters) {
  const auto wall0 = std::chrono::steady_clock::now();
  TrialRealism tr;
  tr.path = path;
  tr.name = fs::path(path).stem().string();
  tr.category = o.category ? *o.category : category_of(fs::path(path).filename().string());

  std::optional<ImuLogFormat> format;
  if (!o.format_file.empty()) format = load_imu_log_format(o.format_file);
  const ImuLog log = read_trial(path, format ? &*format : nullptr);
  const sim::RecordedTrajectory traj(pose_samples(log), sim::TrajectoryParams{}, path);
  tr.derivation = check_derivation(log, traj);

  // The sensor: identified from the rest segments; its magnetometer offset and soft iron from the
  // field fit, which sees every attitude.
  const auto rest = rest_segments(log);
  if (rest.empty())
    throw std::runtime_error(path + ": no rest segment of " + std::to_string(kMinRestS) +
                             " s or more: the sensor's noise cannot be identified");
  tr.sensor = sim::sensors::identify_sensor(rest);
  FitOptions fit_options;
  fit_options.field_norm_uT = tr.sensor.field_norm_uT;
  tr.disturbance = fit_disturbances(log, traj, tr.derivation, tr.category, fit_options);

  const std::string dir = o.out_dir.empty() ? "" : o.out_dir + "/" + tr.name;
  if (!dir.empty()) sim::io::prepare_output_dir(dir);
  SyntheticSetup setup = synthetic_setup(tr.sensor, tr.disturbance, traj, dir, tr.name);
  setup.clock_offset_s = tr.derivation.clock_offset_s;

  std::vector<LogTrace> real_traces(filters.size()), synth_traces(filters.size());
  std::vector<RmsSplit> real(filters.size());
  for (size_t k = 0; k < filters.size(); ++k)
    real[k] = score_log_estimate(log, filters[k].filter, &real_traces[k]);
  std::vector<std::vector<RmsSplit>> synth(filters.size());
  for (int s = 0; s < o.seeds; ++s) {
    const ImuLog twin = synthesize(log, traj, setup, o.seed + static_cast<uint64_t>(s));
    for (size_t k = 0; k < filters.size(); ++k) {
      synth[k].push_back(
          score_log_estimate(twin, filters[k].filter, s == 0 ? &synth_traces[k] : nullptr));
    }
  }
  for (size_t k = 0; k < filters.size(); ++k) {
    FilterRealism f;
    f.key = filters[k].key;
    f.label = filters[k].label;
    f.real = real[k];
    f.synthetic.mean = mean_of(synth[k]);
    f.synthetic.stddev = stddev_of(synth[k], f.synthetic.mean);
    f.ratio_total = ratio(f.synthetic.mean.total_deg, f.real.total_deg);
    f.ratio_heading = ratio(f.synthetic.mean.heading_deg, f.real.heading_deg);
    f.ratio_inclination = ratio(f.synthetic.mean.inclination_deg, f.real.inclination_deg);
    tr.filters.push_back(f);
  }
  if (!dir.empty()) {
    write_traces(dir + "/errors_real.csv", filters, real_traces);
    write_traces(dir + "/errors_synthetic.csv", filters, synth_traces);
  }
  tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return tr;
}

}  // namespace

std::vector<FilterSetting> table_filters(const std::string& tuned_file) {
  std::vector<FilterSetting> f;
  LogFilter bench;
  bench.algorithm = LogAlgorithm::kMahony;
  bench.mahony_ekf = broad_benchmark_mahony();
  f.push_back({"benchmark_mahony", "Mahony kp 0.74 ki 0.0012, no gates (benchmark)", bench});
  f.push_back({"firmware_defaults", "firmware defaults (Mahony-EKF)", LogFilter{}});
  if (!tuned_file.empty()) {
    LogFilter tuned;
    // Any filter: the file may set `algorithm`.
    firmware::tools::read_filter_file(tuned_file, tuned);
    f.push_back({"tuned", "tuned: " + fs::path(tuned_file).filename().string(), tuned});
  }
  LogFilter vqf;
  vqf.algorithm = LogAlgorithm::kVqf;
  f.push_back({"vqf", "VQF (Laidig & Seel 2023), defaults", vqf});
  return f;
}

std::vector<TrialRealism> run_realism(const RealismOptions& o) {
  if (o.seeds < 1) throw std::runtime_error("--seeds: at least 1");
  const std::vector<std::string> files = list_trials(o.dir);
  const std::vector<FilterSetting> filters = table_filters(o.tuned_file);
  std::vector<TrialRealism> out(files.size());
  std::vector<std::string> errors(files.size());
  if (o.progress) o.progress->stage("trials", files.size(), "trials");
  parallel_for(files.size(), o.jobs, [&](size_t i) {
    try {
      out[i] = run_trial(files[i], o, filters);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
    if (o.progress) o.progress->step(fs::path(files[i]).filename().string());
  });
  for (const auto& e : errors)
    if (!e.empty()) throw std::runtime_error(e);
  if (!o.out_dir.empty()) {
    if (o.progress) o.progress->stage("report");
    write_realism_report(out, o);
  }
  if (o.progress) o.progress->end_stage();
  return out;
}

}  // namespace armtwin::experiments::realism
