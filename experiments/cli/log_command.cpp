#include "experiments/cli/log_command.hpp"

#include "experiments/recordings/log_run.hpp"
#include "experiments/tuning/fusion_file.hpp"
#include "sim/io/text_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

namespace armtwin::experiments::cli {
namespace {

struct LogOptions {
  std::vector<std::string> logs;
  std::string format = "broad", json, series, fusion, algorithm = "mahony_ekf";
  double kp = LogFusionParams{}.mahony.kp;
  double ki = LogFusionParams{}.mahony.ki;
  bool no_mag = false, quiet = false;
};

// The filter and its parameters: the defaults, then --fusion's [fusion] table (which may choose
// the algorithm), then --algorithm, --kp and --ki where given on the command line.
LogFilter filter_from(const LogOptions& o, const CLI::App& sub) {
  LogFilter f;
  if (!o.fusion.empty()) tuning::read_filter_file(o.fusion, f);
  if (o.fusion.empty() || sub.count("--algorithm") > 0) f.algorithm = parse_algorithm(o.algorithm);
  if (sub.count("--kp") > 0) f.mahony_ekf.mahony.kp = static_cast<fusion::Scalar>(o.kp);
  if (sub.count("--ki") > 0) f.mahony_ekf.mahony.ki = static_cast<fusion::Scalar>(o.ki);
  if (!(f.mahony_ekf.mahony.kp >= 0.0f) || !std::isfinite(f.mahony_ekf.mahony.kp))
    throw std::runtime_error("--kp: a finite gain >= 0 is needed, not " + std::to_string(o.kp));
  if (!(f.mahony_ekf.mahony.ki >= 0.0f) || !std::isfinite(f.mahony_ekf.mahony.ki))
    throw std::runtime_error("--ki: a finite gain >= 0 is needed, not " + std::to_string(o.ki));
  f.mahony_ekf.mahony.use_magnetometer = !o.no_mag;
  f.madgwick.use_magnetometer = !o.no_mag;
  f.vqf.use_magnetometer = !o.no_mag;
  return f;
}

// The logs named: files as they are, directories as their trials (list_trials).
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

// The BROAD README's figures for the same six trials (RMS total / heading / inclination, deg).
struct Reference {
  const char* file;
  RmsSplit mahony_074;  // widely used Mahony, Kp 0.74, Ki 0.0012
  RmsSplit vqf;         // VQF, default settings
};
constexpr Reference kBroad[] = {
    {"02_undisturbed_slow_rotation_B.csv", {2.97, 2.89, 0.66}, {1.38, 1.31, 0.43}},
    {"06_undisturbed_fast_rotation_A.csv", {4.29, 3.84, 1.90}, {4.03, 3.95, 0.80}},
    {"15_undisturbed_fast_translation_A.csv", {9.20, 6.95, 6.04}, {2.31, 2.26, 0.47}},
    {"24_disturbed_tapping_A.csv", {2.15, 1.89, 1.01}, {1.55, 1.42, 0.61}},
    {"30_disturbed_stationary_magnet_C.csv", {10.93, 7.39, 8.07}, {2.57, 2.25, 1.25}},
    {"33_disturbed_attached_magnet_2cm.csv", {10.96, 8.39, 7.07}, {3.75, 3.70, 0.60}},
};

std::string fmt(const RmsSplit& r) {
  char b[64];
  std::snprintf(b, sizeof b, "%5.2f / %5.2f / %5.2f", r.total_deg, r.heading_deg,
                r.inclination_deg);
  return b;
}

std::string default_broad_dir() {
  const std::string built = std::string(ARMTWIN_BINARY_DIR) + "/data/broad";
  return built;
}

}  // namespace

void register_log_commands(CLI::App& app,
                           std::function<void(CLI::App*, std::function<int()>)> add) {
  {
    auto o = std::make_shared<LogOptions>();
    auto* sub = app.add_subcommand(
        "log",
        "Run recorded IMU logs (CSV, BROAD .mat files, or directories of them) through one of "
        "the firmware's filters and, where a log has a reference orientation, score it (BROAD "
        "rule: RMS total/heading/inclination); several logs give a table and their mean.");
    sub->add_option("logs", o->logs, "Log files (CSV with a header row, or BROAD .mat) or folders")
        ->required()
        ->check(CLI::ExistingPath);
    sub->add_option("--format", o->format,
                    "\"broad\" (the BROAD trials' columns) or a format file (TOML: columns, units, "
                    "axes, reference frame; docs/recordings.md)")
        ->capture_default_str();
    sub->add_option("--algorithm", o->algorithm,
                    "mahony_ekf (the firmware's output), mahony (before the EKF), madgwick or vqf")
        ->capture_default_str();
    sub->add_option("--fusion", o->fusion,
                    "A [fusion] table (best.toml, a scenario's keys): the algorithm and the "
                    "filters' parameters (docs/fusion.md)");
    sub->add_option("--kp", o->kp, "Mahony proportional gain [rad/s per unit error]")
        ->capture_default_str();
    sub->add_option("--ki", o->ki, "Mahony integral gain [rad/s^2 per unit error]")
        ->capture_default_str();
    sub->add_flag("--no-mag", o->no_mag, "6-axis: ignore the magnetometer");
    sub->add_option("--json", o->json, "Write the scores as JSON here");
    sub->add_option("--series", o->series,
                    "Write per-sample reference and estimates (CSV) here (one log only)");
    sub->add_flag("-q,--quiet", o->quiet, "Print only the mean");
    add(sub, [o, sub] {
      const LogFilter filter = filter_from(*o, *sub);
      const ImuLogFormat f = o->format == "broad" ? broad_format() : load_imu_log_format(o->format);
      const std::vector<std::string> logs = expand_logs(o->logs);
      if (!o->series.empty() && logs.size() != 1)
        throw std::runtime_error("--series takes one log, not " + std::to_string(logs.size()));
      nlohmann::json all;
      std::vector<RmsSplit> estimates;
      if (!o->quiet)
        std::printf("%-44s %8s %8s  RMS error [deg] total / heading / inclination (%s)\n", "log",
                    "rows", "scored", algorithm_name(filter.algorithm));
      for (const auto& path : logs) {
        const ImuLog log = read_trial(path, &f);
        // The Mahony-EKF's two outputs for the existing keys, the chosen filter's as `estimate`.
        const LogScore s = score_log(log, filter.mahony_ekf, nullptr, o->series);
        // A log that has reference columns and scores no row would print as a perfect zero.
        const bool mat = std::filesystem::path(path).extension() != ".csv" &&
                         std::filesystem::path(path).extension() != ".CSV";
        if (s.scored == 0 && (mat || f.has_reference())) {
          throw std::runtime_error(
              path + ": no row scored: " +
              (log.has_reference
                   ? std::string("every row with a reference orientation has '") +
                         (mat ? std::string("movement") : f.scored) + "' = 0"
                   : std::string("no row has a reference orientation (") +
                         (mat ? std::string("opt_quat") : f.reference[0] + ", ...") +
                         " nan or zero on every row)"));
        }
        nlohmann::json j = to_json(s);
        j["algorithm"] = algorithm_name(filter.algorithm);
        if (s.scored == 0) {  // nothing to report, rather than RMS errors of zero
          j.erase("before_correction_mahony");
          j.erase("after_correction_mahony_ekf");
        }
        RmsSplit est;
        if (s.scored > 0) {
          est = filter.algorithm == LogAlgorithm::kMahonyEkf ? s.after
                : filter.algorithm == LogAlgorithm::kMahony  ? s.before
                                                             : score_log_estimate(log, filter);
          estimates.push_back(est);
          j["estimate"] = to_json(est);
        }
        all["logs"][path] = j;
        if (!o->quiet)
          std::printf("%-44s %8lld %8lld  %s\n",
                      std::filesystem::path(path).filename().string().c_str(),
                      static_cast<long long>(s.samples), static_cast<long long>(s.scored),
                      s.scored > 0 ? fmt(est).c_str() : "(no reference columns)");
      }
      // The mean over the logs that were scored; none (a format without a reference): no mean.
      const RmsSplit mean = mean_of(estimates);
      std::printf("%-44s %8s %8s  %s\n", "mean", "", "",
                  estimates.empty() ? "(nothing scored: no reference)" : fmt(mean).c_str());
      // One log: its object as before, with `estimate`; several: each under `logs`, and the mean.
      nlohmann::json out = logs.size() == 1 ? all["logs"][logs[0]] : all;
      if (logs.size() > 1) {
        if (!estimates.empty()) out["mean"]["estimate"] = to_json(mean);
        out["algorithm"] = algorithm_name(filter.algorithm);
      }
      if (!o->json.empty()) sim::io::write_file_atomically(o->json, out.dump(2) + "\n");
      return 0;
    });
  }
  {
    auto dir = std::make_shared<std::string>(default_broad_dir());
    auto json = std::make_shared<std::string>();
    auto* sub = app.add_subcommand(
        "broad",
        "Score the firmware's fusion (robust default and the paper's algorithm), Madgwick and our "
        "VQF on the six shipped BROAD trials (real IMU data "
        "with optical truth, CC BY 4.0, Laidig et al. 2021) beside the benchmark's reference "
        "figures.");
    sub->add_option("--data", *dir, "Directory with the trials' CSV files")->capture_default_str();
    sub->add_option("--json", *json, "Write all scores as JSON here");
    add(sub, [dir, json] {
      nlohmann::json all;
      std::printf("BROAD trials, RMS error in degrees: total / heading / inclination\n");
      // Columns: the firmware's robust default (Mahony alone and with the EKF), the paper's
      // algorithm, the benchmark's Mahony setting beside its published figure, Madgwick, VQF
      // beside its published figure.
      const char* heads[] = {"ours: Mahony (default)", "ours: Mahony-EKF", "ours: paper's M-EKF",
                             "ours: Mahony as bench.", "ref: Mahony .74/.0012", "ours: Madgwick",
                             "ours: VQF", "ref: VQF"};
      constexpr int kColumns = 8;
      std::printf("%-6s", "trial");
      for (const char* h : heads) std::printf(" %-24s", h);
      std::printf("\n");
      std::vector<RmsSplit> columns[kColumns];
      for (const auto& ref : kBroad) {
        const std::string path = *dir + "/" + ref.file;
        const ImuLog log = read_trial(path);
        const LogScore ours = score_log(log, LogFusionParams{});
        const LogScore paper = score_log(log, fusion::paperMahonyEkfParams<fusion::Scalar>());
        const LogScore theirs = score_log(log, broad_benchmark_mahony());
        LogFilter vqf, madgwick;
        vqf.algorithm = LogAlgorithm::kVqf;
        madgwick.algorithm = LogAlgorithm::kMadgwick;
        const RmsSplit our_vqf = score_log_estimate(log, vqf);
        const RmsSplit our_madgwick = score_log_estimate(log, madgwick);
        const RmsSplit row[kColumns] = {ours.before,   ours.after,   paper.after, theirs.before,
                                        ref.mahony_074, our_madgwick, our_vqf,     ref.vqf};
        const std::string trial = std::string(ref.file).substr(0, 2);
        std::printf("%-6s", trial.c_str());
        for (int c = 0; c < kColumns; ++c) {
          std::printf(" %-24s", fmt(row[c]).c_str());
          columns[c].push_back(row[c]);
        }
        std::printf("\n");
        all[ref.file] = {{"default_params", to_json(ours)},
                         {"paper_algorithm", to_json(paper)},
                         {"mahony_kp0.74_ki0.0012", to_json(theirs)},
                         {"madgwick", to_json(our_madgwick)},
                         {"vqf", to_json(our_vqf)},
                         {"reference_mahony_kp0.74_ki0.0012", to_json(ref.mahony_074)},
                         {"reference_vqf", to_json(ref.vqf)}};
      }
      std::printf("%-6s", "mean");
      for (int c = 0; c < kColumns; ++c) std::printf(" %-24s", fmt(mean_of(columns[c])).c_str());
      std::printf("\n");
      if (!json->empty()) sim::io::write_file_atomically(*json, all.dump(2) + "\n");
      return 0;
    });
  }
}

}  // namespace armtwin::experiments::cli
