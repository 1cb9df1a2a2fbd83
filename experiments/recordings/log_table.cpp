#include "experiments/recordings/log_table.hpp"

#include <filesystem>
#include <stdexcept>

namespace armtwin::experiments {

std::vector<std::string> expand_logs(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const auto& a : args) {
    if (std::filesystem::is_directory(a)) {
      for (auto& f : list_trials(a)) out.push_back(f);
    } else {
      out.push_back(a);
    }
  }
  return out;
}

nlohmann::json to_json(const RmsSplit& r) {
  return {{"total_rms_deg", r.total_deg},
          {"heading_rms_deg", r.heading_deg},
          {"inclination_rms_deg", r.inclination_deg}};
}

nlohmann::json to_json(const LogScore& s) {
  return {{"samples", s.samples},
          {"scored_samples", s.scored},
          {"duration_s", s.duration_s},
          {"before_correction_mahony", to_json(s.before)},
          {"after_correction_mahony_ekf", to_json(s.after)}};
}

LogRow score_log_row(const std::string& path, const ImuLogFormat& format, const LogFilter& filter,
                     const std::string& series_csv) {
  const ImuLog log = read_trial(path, &format);
  LogRow row;
  row.path = path;
  // The Mahony-EKF's two outputs for the existing keys, the chosen filter's as `estimate`.
  row.score = score_log(log, filter.mahony_ekf, nullptr, series_csv);
  const LogScore& s = row.score;
  const bool mat = std::filesystem::path(path).extension() != ".csv" &&
                   std::filesystem::path(path).extension() != ".CSV";
  if (s.scored == 0 && (mat || format.has_reference())) {
    throw std::runtime_error(
        path + ": no row scored: " +
        (log.has_reference
             ? std::string("every row with a reference orientation has '") +
                   (mat ? std::string("movement") : format.scored) + "' = 0"
             : std::string("no row has a reference orientation (") +
                   (mat ? std::string("opt_quat") : format.reference[0] + ", ...") +
                   " nan or zero on every row)"));
  }
  row.json = to_json(s);
  row.json["algorithm"] = algorithm_name(filter.algorithm);
  if (s.scored == 0) {
    row.json.erase("before_correction_mahony");
    row.json.erase("after_correction_mahony_ekf");
  } else {
    row.estimate = filter.algorithm == LogAlgorithm::kMahonyEkf ? s.after
                   : filter.algorithm == LogAlgorithm::kMahony  ? s.before
                                                                : score_log_estimate(log, filter);
    row.json["estimate"] = to_json(*row.estimate);
  }
  return row;
}

nlohmann::json log_table_json(const std::vector<LogRow>& rows, LogAlgorithm algorithm) {
  nlohmann::json all;
  std::vector<RmsSplit> estimates;
  for (const LogRow& r : rows) {
    all["logs"][r.path] = r.json;
    if (r.estimate) estimates.push_back(*r.estimate);
  }
  if (rows.size() == 1) return all["logs"][rows[0].path];
  if (!estimates.empty()) all["mean"]["estimate"] = to_json(mean_of(estimates));
  all["algorithm"] = algorithm_name(algorithm);
  return all;
}

const std::array<BroadReference, 6> kBroadReferences = {{
    {"02_undisturbed_slow_rotation_B.csv", {2.97, 2.89, 0.66}, {1.38, 1.31, 0.43}},
    {"06_undisturbed_fast_rotation_A.csv", {4.29, 3.84, 1.90}, {4.03, 3.95, 0.80}},
    {"15_undisturbed_fast_translation_A.csv", {9.20, 6.95, 6.04}, {2.31, 2.26, 0.47}},
    {"24_disturbed_tapping_A.csv", {2.15, 1.89, 1.01}, {1.55, 1.42, 0.61}},
    {"30_disturbed_stationary_magnet_C.csv", {10.93, 7.39, 8.07}, {2.57, 2.25, 1.25}},
    {"33_disturbed_attached_magnet_2cm.csv", {10.96, 8.39, 7.07}, {3.75, 3.70, 0.60}},
}};

const std::array<const char*, kBroadColumns> kBroadColumnHeads = {
    "ours: Mahony (default)", "ours: Mahony-EKF", "ours: paper's M-EKF",
    "ours: Mahony as bench.", "ref: Mahony .74/.0012", "ours: Madgwick",
    "ours: VQF",              "ref: VQF"};

BroadRow score_broad_trial(const std::string& dir, const BroadReference& ref) {
  const ImuLog log = read_trial(dir + "/" + ref.file);
  const LogScore ours = score_log(log, LogFusionParams{});
  const LogScore paper = score_log(log, fusion::paperMahonyEkfParams<fusion::Scalar>());
  const LogScore theirs = score_log(log, broad_benchmark_mahony());
  LogFilter vqf, madgwick;
  vqf.algorithm = LogAlgorithm::kVqf;
  madgwick.algorithm = LogAlgorithm::kMadgwick;
  const RmsSplit our_vqf = score_log_estimate(log, vqf);
  const RmsSplit our_madgwick = score_log_estimate(log, madgwick);
  BroadRow row;
  row.columns = {ours.before,    ours.after,   paper.after, theirs.before,
                 ref.mahony_074, our_madgwick, our_vqf,     ref.vqf};
  row.json = {{"default_params", to_json(ours)},
              {"paper_algorithm", to_json(paper)},
              {"mahony_kp0.74_ki0.0012", to_json(theirs)},
              {"madgwick", to_json(our_madgwick)},
              {"vqf", to_json(our_vqf)},
              {"reference_mahony_kp0.74_ki0.0012", to_json(ref.mahony_074)},
              {"reference_vqf", to_json(ref.vqf)}};
  return row;
}

}  // namespace armtwin::experiments
