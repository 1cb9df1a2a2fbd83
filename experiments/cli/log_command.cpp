#include "experiments/cli/log_command.hpp"

#include "experiments/cli/common_options.hpp"
#include "experiments/recordings/log_table.hpp"
#include "experiments/runner/progress.hpp"
#include "firmware/tools/fusion_file.hpp"
#include "sim/io/data_dir.hpp"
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
  if (!o.fusion.empty()) firmware::tools::read_filter_file(o.fusion, f);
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

std::string fmt(const RmsSplit& r) {
  char b[64];
  std::snprintf(b, sizeof b, "%5.2f / %5.2f / %5.2f", r.total_deg, r.heading_deg,
                r.inclination_deg);
  return b;
}

std::string default_broad_dir() {
  return sim::io::broad_dir();
}

}  // namespace

void register_log_commands(CLI::App& app, AddAction add) {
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
    add_json_option(sub, o->json, "Write the scores here");
    sub->add_option("--series", o->series,
                    "Write per-sample reference and estimates (CSV) here (one log only)");
    add_quiet_flag(sub, o->quiet, "Print only the mean");
    add(sub, [o, sub] {
      const LogFilter filter = filter_from(*o, *sub);
      const ImuLogFormat f = o->format == "broad" ? broad_format() : load_imu_log_format(o->format);
      const std::vector<std::string> logs = expand_logs(o->logs);
      if (!o->series.empty() && logs.size() != 1)
        throw std::runtime_error("--series takes one log, not " + std::to_string(logs.size()));
      std::vector<LogRow> rows;
      std::vector<RmsSplit> estimates;
      if (!o->quiet)
        std::printf("%-44s %8s %8s  RMS error [deg] total / heading / inclination (%s)\n", "log",
                    "rows", "scored", algorithm_name(filter.algorithm));
      std::fflush(stdout);
      // Over several logs: a bar on a terminal (the table's rows printed through it).
      experiments::Progress progress(
          logs.size() > 1 ? experiments::progress_mode(o->quiet) : experiments::ProgressMode::kOff,
          "log");
      progress.stage("logs", logs.size(), "logs");
      for (const auto& path : logs) {
        const std::string name = std::filesystem::path(path).filename().string();
        rows.push_back(score_log_row(path, f, filter, o->series));
        const LogRow& r = rows.back();
        if (r.estimate) estimates.push_back(*r.estimate);
        if (!o->quiet) {
          char line[256];
          std::snprintf(line, sizeof line, "%-44s %8lld %8lld  %s", name.c_str(),
                        static_cast<long long>(r.score.samples),
                        static_cast<long long>(r.score.scored),
                        r.estimate ? fmt(*r.estimate).c_str() : "(no reference columns)");
          progress.print(stdout, line);
        }
        progress.step(name);
      }
      progress.end_stage();
      // The mean over the logs that were scored; none (a format without a reference): no mean.
      std::printf("%-44s %8s %8s  %s\n", "mean", "", "",
                  estimates.empty() ? "(nothing scored: no reference)"
                                    : fmt(mean_of(estimates)).c_str());
      write_json_file(o->json, log_table_json(rows, filter.algorithm).dump(2));
      return 0;
    });
  }
  {
    auto dir = std::make_shared<std::string>(default_broad_dir());
    auto json = std::make_shared<std::string>();
    auto quiet = std::make_shared<bool>(false);
    auto* sub = app.add_subcommand(
        "broad",
        "Score the firmware's fusion (robust default and the paper's algorithm), Madgwick and our "
        "VQF on the six shipped BROAD trials (real IMU data "
        "with optical truth, CC BY 4.0, Laidig et al. 2021) beside the benchmark's reference "
        "figures.");
    sub->add_option("--data", *dir, "Directory with the trials' CSV files")->capture_default_str();
    add_json_option(sub, *json, "Write all scores here");
    add_quiet_flag(sub, *quiet, "Print only the mean row");
    add(sub, [dir, json, quiet] {
      nlohmann::json all;
      if (!*quiet) {
        std::printf("BROAD trials, RMS error in degrees: total / heading / inclination\n");
        std::printf("%-6s", "trial");
        for (const char* h : kBroadColumnHeads) std::printf(" %-24s", h);
        std::printf("\n");
      }
      std::vector<RmsSplit> columns[kBroadColumns];
      for (const auto& ref : kBroadReferences) {
        const BroadRow row = score_broad_trial(*dir, ref);
        const std::string trial = std::string(ref.file).substr(0, 2);
        if (!*quiet) std::printf("%-6s", trial.c_str());
        for (int c = 0; c < kBroadColumns; ++c) {
          if (!*quiet) std::printf(" %-24s", fmt(row.columns[c]).c_str());
          columns[c].push_back(row.columns[c]);
        }
        if (!*quiet) std::printf("\n");
        all[ref.file] = row.json;
      }
      std::printf("%-6s", "mean");
      for (int c = 0; c < kBroadColumns; ++c)
        std::printf(" %-24s", fmt(mean_of(columns[c])).c_str());
      std::printf("\n");
      write_json_file(*json, all.dump(2));
      return 0;
    });
  }
}

}  // namespace armtwin::experiments::cli
