#include "experiments/cli/truth_command.hpp"

#include "experiments/cli/common_options.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace armtwin::experiments::cli {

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
  const TruthSummary s = write_truth(sc, out);
  if (!o.json.empty()) {
    nlohmann::json j = {{"scenario", s.name},
                        {"output", out},
                        {"samples", s.samples},
                        {"duration_s", s.duration_s},
                        {"max_rate_dps", {s.max_rate_dps[0], s.max_rate_dps[1]}},
                        {"specific_force_min_m_s2", {s.f_min[0], s.f_min[1]}},
                        {"specific_force_max_m_s2", {s.f_max[0], s.f_max[1]}}};
    for (size_t i = 0; i < s.joints.size(); ++i)
      j["joints_deg"][s.joints[i]] = {s.q_min_deg[i], s.q_max_deg[i]};
    write_json_file(o.json, j.dump(2));
  }
  if (!o.quiet) {
    print_summary_header();
    print_summary(s);
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace armtwin::experiments::cli
