// Recorded logs as tuning streams (log_streams.hpp): loading, the parameters a log runs with, and
// its objective components from score_log.
#include "experiments/tuning/log_streams.hpp"

#include "experiments/runner/parallel.hpp"
#include "sim/io/data_dir.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace armtwin::experiments::tuning {

LogStream load_log_stream(const LogRef& ref) {
  const ImuLogFormat format =
      ref.format_path.empty() ? broad_format() : load_imu_log_format(ref.format_path);
  LogStream s;
  s.name = ref.name;
  s.weight = ref.weight;
  s.log = read_trial(ref.path, &format);
  // Nothing scored would give an objective of 0, the best a search could find.
  if (score_log(s.log, LogFusionParams{}).scored == 0)
    throw std::runtime_error(ref.path +
                             ": no scored sample (no reference orientation, or no row marked "
                             "scored): a log without them cannot be tuned on");
  return s;
}

std::vector<LogStream> load_log_streams(const std::vector<LogRef>& refs, int jobs) {
  std::vector<LogStream> out(refs.size());
  parallel_for(refs.size(), jobs, [&](size_t i) { out[i] = load_log_stream(refs[i]); });
  return out;
}

LogFilter log_params_at(const TuneDefinition& def, const std::vector<double>* u) {
  LogFilter f{};
  f.algorithm = def.algorithm;
  if (u)
    for (size_t i = 0; i < def.params.size(); ++i)
      apply_filter_param(f, def.params[i].key, to_value(def.params[i], (*u)[i]));
  return f;
}

StreamMetrics log_metrics(const ImuLog& log, const LogFilter& filter, const ObjectiveSpec& o) {
  LogTrace trace;
  RmsSplit r;
  bool after = true;
  if (filter.algorithm == fusion::Algorithm::kMahonyEkf) {
    const LogScore s = score_log(log, filter.mahony_ekf, &trace);
    after = o.method == kAfter;
    r = after ? s.after : s.before;
  } else {
    r = score_log_estimate(log, filter, &trace);
  }
  StreamMetrics m;
  m.total_rms_deg = r.total_deg;
  m.heading_rms_deg = r.heading_deg;
  m.inclination_rms_deg = r.inclination_deg;
  for (const RmsSplit& e : after ? trace.err_after : trace.err_before)
    m.worst_deg = std::max(m.worst_deg, e.total_deg);
  return m;
}

std::string shipped_broad_dir() {
  return sim::io::broad_dir();
}

std::string find_trial(const std::string& trial, const std::string& dir) {
  std::vector<std::string> hits;
  for (const auto& f : list_trials(dir)) {
    const std::string stem = std::filesystem::path(f).stem().string();
    if (stem == trial || stem.rfind(trial + "_", 0) == 0) hits.push_back(f);
  }
  if (hits.size() == 1) return hits[0];
  if (hits.empty())
    throw std::invalid_argument("no trial \"" + trial + "\" in " + dir +
                                " (the build extracts the shipped BROAD trials there)");
  throw std::invalid_argument("trial \"" + trial + "\" names " + std::to_string(hits.size()) +
                              " files in " + dir + ": " + hits[0] + ", " + hits[1] + ", ...");
}

ImuLog fit_log_duration(const ImuLog& log, double seconds) {
  if (log.rows.size() < 2) throw std::invalid_argument("fit_log_duration: fewer than two rows");
  ImuLog out;
  out.path = log.path;
  out.has_position = log.has_position;
  out.has_reference = log.has_reference;
  const double t0 = log.rows.front().t_s;
  const double step = log.rows[1].t_s - t0;
  const double span = log.rows.back().t_s - t0 + step;  // one copy, seam included
  for (int copy = 0;; ++copy) {
    for (ImuLogSample s : log.rows) {
      s.t_s += copy * span;
      if (s.t_s - t0 > seconds) {
        if (out.rows.size() < 2)
          throw std::invalid_argument("fit_log_duration: shorter than two rows");
        out.rate_hz =
            static_cast<double>(out.rows.size() - 1) / (out.rows.back().t_s - out.rows.front().t_s);
        return out;
      }
      out.rows.push_back(s);
    }
  }
}

}  // namespace armtwin::experiments::tuning
