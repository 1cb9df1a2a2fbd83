// Recorded IMU logs from Python (experiments/recordings): a trial's samples as arrays, a log
// scored as `armtwin log` scores it (with every scored row's errors), the BROAD table of
// `armtwin broad`.
#include "experiments/python/py_common.hpp"

#include "experiments/recordings/imu_log.hpp"
#include "experiments/recordings/log_run.hpp"
#include "experiments/recordings/log_table.hpp"
#include "firmware/tools/fusion_file.hpp"
#include "sim/io/data_dir.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace armtwin::python {
namespace {

using namespace armtwin::experiments;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The shipped trials: the build's unpacked ones, or an install's (sim/io/data_dir.hpp).
std::string default_broad_dir() { return sim::io::broad_dir(); }

ImuLogFormat format_of(const std::string& format) {
  return format == "broad" ? broad_format() : load_imu_log_format(format);
}

py::dict read_trial_py(const std::string& path, const std::string& format) {
  const ImuLogFormat f = format_of(format);
  const ImuLog log = read_trial(path, &f);
  std::vector<double> t, line;
  std::vector<std::array<double, 3>> gyr, acc, mag, pos;
  std::vector<std::array<double, 4>> ref;
  std::vector<bool> scored;
  for (const ImuLogSample& s : log.rows) {
    t.push_back(s.t_s);
    line.push_back(static_cast<double>(s.line));
    gyr.push_back({s.omega_S.x(), s.omega_S.y(), s.omega_S.z()});
    acc.push_back({s.f_S.x(), s.f_S.y(), s.f_S.z()});
    mag.push_back(s.has_mag ? std::array<double, 3>{s.m_S.x(), s.m_S.y(), s.m_S.z()}
                            : std::array<double, 3>{kNan, kNan, kNan});
    const auto& q = s.q_ref_WS;
    ref.push_back(s.has_reference ? std::array<double, 4>{q.w(), q.x(), q.y(), q.z()}
                                  : std::array<double, 4>{kNan, kNan, kNan, kNan});
    pos.push_back(s.has_position
                      ? std::array<double, 3>{s.p_ref_W.x(), s.p_ref_W.y(), s.p_ref_W.z()}
                      : std::array<double, 3>{kNan, kNan, kNan});
    scored.push_back(s.scored);
  }
  py::dict d;
  d["path"] = path;
  d["rate_hz"] = log.rate_hz;
  d["t_s"] = to_array(t);
  d["line"] = to_array(line).attr("astype")("int64");
  d["gyr_rad_s"] = to_array(gyr);
  d["acc_m_s2"] = to_array(acc);
  d["mag_uT"] = to_array(mag);
  d["q_ref_WS"] = to_array(ref);
  d["p_ref_W_m"] = to_array(pos);
  d["scored"] = to_bool_array(scored);
  return d;
}

// The filter as `armtwin log` builds it from its options: the defaults, a fusion file, then the
// algorithm, kp and ki where given; the magnetometer switch for every filter.
LogFilter filter_of(const std::optional<std::string>& algorithm,
                    const std::optional<std::string>& fusion, const std::optional<double>& kp,
                    const std::optional<double>& ki, bool use_magnetometer) {
  LogFilter f;
  if (fusion) firmware::tools::read_filter_file(*fusion, f);
  if (!fusion || algorithm) f.algorithm = parse_algorithm(algorithm.value_or("mahony_ekf"));
  auto gain = [](const char* name, double v) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw py::value_error(std::string(name) + ": a finite gain >= 0 is needed, not " +
                            std::to_string(v));
    return static_cast<fusion::Scalar>(v);
  };
  if (kp) f.mahony_ekf.mahony.kp = gain("kp", *kp);
  if (ki) f.mahony_ekf.mahony.ki = gain("ki", *ki);
  f.mahony_ekf.mahony.use_magnetometer = use_magnetometer;
  f.madgwick.use_magnetometer = use_magnetometer;
  f.vqf.use_magnetometer = use_magnetometer;
  return f;
}

py::dict errors_dict(const std::vector<double>& t_s, const std::vector<RmsSplit>& e) {
  std::vector<double> total, heading, inclination;
  for (const RmsSplit& r : e) {
    total.push_back(r.total_deg);
    heading.push_back(r.heading_deg);
    inclination.push_back(r.inclination_deg);
  }
  py::dict d;
  d["t_s"] = to_array(t_s);
  d["total_deg"] = to_array(total);
  d["heading_deg"] = to_array(heading);
  d["inclination_deg"] = to_array(inclination);
  return d;
}

py::dict log_py(const std::string& path, const std::optional<std::string>& algorithm,
                const std::optional<std::string>& fusion, const std::optional<double>& kp,
                const std::optional<double>& ki, bool use_magnetometer,
                const std::string& format) {
  const LogFilter filter = filter_of(algorithm, fusion, kp, ki, use_magnetometer);
  const ImuLogFormat f = format_of(format);
  LogRow row;
  LogTrace mekf, estimate;
  {
    py::gil_scoped_release unlocked;
    // The scores exactly as `armtwin log` computes them; the errors of each row from the same
    // filters over the same log.
    row = score_log_row(path, f, filter);
    if (row.estimate) {
      const ImuLog log = read_trial(path, &f);
      score_log(log, filter.mahony_ekf, &mekf);
      if (filter.algorithm == LogAlgorithm::kMahonyEkf || filter.algorithm == LogAlgorithm::kMahony)
        estimate = mekf;
      else
        score_log_estimate(log, filter, &estimate);
    }
  }
  const bool before = filter.algorithm == LogAlgorithm::kMahony;
  py::dict d;
  d["path"] = path;
  d["algorithm"] = algorithm_name(filter.algorithm);
  d["scores"] = to_python(row.json);
  d["errors"] = errors_dict(estimate.t_s, before ? estimate.err_before : estimate.err_after);
  py::dict m;
  m["before"] = errors_dict(mekf.t_s, mekf.err_before);
  m["after"] = errors_dict(mekf.t_s, mekf.err_after);
  d["mahony_ekf"] = m;
  return d;
}

py::object broad_py(const std::optional<std::string>& dir) {
  nlohmann::json all;
  {
    py::gil_scoped_release unlocked;
    for (const auto& ref : kBroadReferences)
      all[ref.file] = score_broad_trial(dir.value_or(default_broad_dir()), ref).json;
  }
  return to_python(all);
}

py::dict broad_table_py(const std::optional<std::string>& dir) {
  std::vector<BroadRow> rows;
  {
    py::gil_scoped_release unlocked;
    for (const auto& ref : kBroadReferences)
      rows.push_back(score_broad_trial(dir.value_or(default_broad_dir()), ref));
  }
  py::dict table;
  std::array<std::vector<RmsSplit>, kBroadColumns> columns;
  auto as_rows = [](const auto& splits) {
    std::vector<std::array<double, 3>> r;
    for (const RmsSplit& s : splits) r.push_back({s.total_deg, s.heading_deg, s.inclination_deg});
    return to_array(r);
  };
  for (size_t i = 0; i < rows.size(); ++i) {
    table[py::str(kBroadReferences[i].file)] = as_rows(rows[i].columns);
    for (int c = 0; c < kBroadColumns; ++c) columns[c].push_back(rows[i].columns[c]);
  }
  std::vector<RmsSplit> mean;
  for (const auto& c : columns) mean.push_back(mean_of(c));
  py::dict d;
  d["columns"] = std::vector<std::string>(kBroadColumnHeads.begin(), kBroadColumnHeads.end());
  d["trials"] = table;
  d["mean"] = as_rows(mean);
  return d;
}

}  // namespace

void bind_logs(py::module_& m) {
  m.def("read_trial", &read_trial_py, py::arg("path"), py::arg("format") = "broad",
        "A recorded IMU log (CSV through `format`: \"broad\" or a format file, or a BROAD .mat) "
        "in our units and frames: t_s, gyr_rad_s, acc_m_s2, mag_uT (NaN rows: no sample), "
        "q_ref_WS, p_ref_W_m (NaN: none), scored, line, rate_hz.");
  m.def("log", &log_py, py::arg("path"), py::arg("algorithm") = py::none(),
        py::arg("fusion") = py::none(), py::arg("kp") = py::none(), py::arg("ki") = py::none(),
        py::arg("use_magnetometer") = true, py::arg("format") = "broad",
        "One log scored as `armtwin log` scores it (the same options): scores (its --json), "
        "errors (every scored row of the chosen filter: t_s, total_deg, heading_deg, "
        "inclination_deg) and mahony_ekf {before, after} (the Mahony-EKF's rows).");
  m.def("broad", &broad_py, py::arg("dir") = py::none(),
        "The six shipped BROAD trials under every filter: `armtwin broad --json`'s object.");
  m.def("broad_table", &broad_table_py, py::arg("dir") = py::none(),
        "`armtwin broad`'s table: columns (heads), trials {file: (8, 3)} and mean (8, 3), RMS "
        "total / heading / inclination [deg].");
  m.attr("default_broad_dir") = default_broad_dir();
}

}  // namespace armtwin::python
