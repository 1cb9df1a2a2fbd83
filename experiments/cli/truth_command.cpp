#include "experiments/cli/truth_command.hpp"

#include "sim/truth/truth_io.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <numbers>

namespace armtwin::experiments::cli {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}

TruthSummary generate_truth(const Scenario& sc, const std::string& output) {
  const auto t0 = std::chrono::steady_clock::now();
  sim::TruthGenerator gen(sc.truth);
  const std::filesystem::path out(output);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  sim::TruthCsvWriter writer(output, gen.joint_names());

  TruthSummary s;
  s.name = sc.name;
  s.output = output;
  s.joints = gen.joint_names();
  s.q_min_deg.assign(s.joints.size(), 1e300);
  s.q_max_deg.assign(s.joints.size(), -1e300);
  sim::TruthSample sample;
  while (gen.next(sample)) {
    writer.write(sample);
    for (int n = 0; n < sim::kNodeCount; ++n) {
      const auto& nt = sample.node[static_cast<size_t>(n)];
      s.max_rate_dps[n] = std::max(s.max_rate_dps[n], nt.omega_S.norm() * kRadToDeg);
      s.f_min[n] = std::min(s.f_min[n], nt.f_S.norm());
      s.f_max[n] = std::max(s.f_max[n], nt.f_S.norm());
    }
    for (size_t j = 0; j < s.joints.size(); ++j) {
      const double q = sample.q_joint[j] * kRadToDeg;
      s.q_min_deg[j] = std::min(s.q_min_deg[j], q);
      s.q_max_deg[j] = std::max(s.q_max_deg[j], q);
    }
    ++s.samples;
  }
  writer.commit();
  s.duration_s = static_cast<double>(s.samples) / sc.truth.rate_hz;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

void print_summary_header() {
  std::printf("%-22s %8s %7s %7s %9s %9s %15s %15s  %s\n", "scenario", "samples", "sim[s]",
              "wall[s]", "|w|ua[dps]", "|w|fa[dps]", "|f|ua[m/s2]", "|f|fa[m/s2]",
              "joint ranges [deg]");
}

void print_summary(const TruthSummary& s) {
  char f_ua[40], f_fa[40];
  std::snprintf(f_ua, sizeof f_ua, "%.2f..%.2f", s.f_min[0], s.f_max[0]);
  std::snprintf(f_fa, sizeof f_fa, "%.2f..%.2f", s.f_min[1], s.f_max[1]);
  std::string joints;
  for (size_t j = 0; j < s.joints.size(); ++j) {
    if (s.q_max_deg[j] - s.q_min_deg[j] < 1e-3 && std::abs(s.q_max_deg[j]) < 1e-3) continue;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s %.1f..%.1f", joints.empty() ? "" : ", ",
                  s.joints[j].c_str(), s.q_min_deg[j], s.q_max_deg[j]);
    joints += buf;
  }
  std::printf("%-22s %8lld %7.1f %7.2f %9.1f %9.1f %15s %15s  %s\n", s.name.c_str(),
              static_cast<long long>(s.samples), s.duration_s, s.wall_s, s.max_rate_dps[0],
              s.max_rate_dps[1], f_ua, f_fa, joints.empty() ? "(all at 0)" : joints.c_str());
}

int run_truth(const TruthOptions& o) {
  const Scenario sc = load_scenario(o.scenario);
  const std::string out = o.output.empty() ? "out/" + sc.name + "/truth.csv" : o.output;
  const TruthSummary s = generate_truth(sc, out);
  if (!o.quiet) {
    print_summary_header();
    print_summary(s);
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace armtwin::experiments::cli
