#include "experiments/runner/truth_run.hpp"

#include "sim/truth/truth_io.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <numbers>

namespace armtwin::experiments {
namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}

TruthSummary write_truth(const Scenario& sc, const std::string& output) {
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

}  // namespace armtwin::experiments
