// The still of a finished run: its truth at the chosen time from its truth.csv (or regenerated:
// the physics is deterministic, so it is the same truth the run saw) and the estimate from its
// series.csv.
#include "experiments/suite/report.hpp"

#include "sim/io/text_io.hpp"

#include "experiments/suite/text.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string_view>

#ifdef ARMTWIN_SUITE_HAVE_RENDER
#include "models/arm_model.hpp"
#include "sim/render/arm_view.hpp"
#include "sim/render/image.hpp"
#include "sim/truth/truth_generator.hpp"
#include "sim/truth/truth_io.hpp"
#endif

namespace armtwin::experiments::suite {

#ifdef ARMTWIN_SUITE_HAVE_RENDER
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The latest series.csv row at or before t_s whose estimates are set; columns by name.
bool estimate_at(const std::string& csv, double t_s, sim::render::EstimateQ& q, double& t_row,
                 std::string& why) {
  std::ifstream in(csv);
  if (!in) {
    why = "cannot read " + csv;
    return false;
  }
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> cols = sim::io::split_csv(line);
  auto col = [&](const std::string& name) {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == name) return static_cast<int>(i);
    return -1;
  };
  int idx[2][3];
  const char* nodes[2] = {"ua", "fa"};
  const char* angles[3] = {"roll", "pitch", "yaw"};
  for (int n = 0; n < 2; ++n)
    for (int a = 0; a < 3; ++a) {
      idx[n][a] = col(std::string(nodes[n]) + "_after_" + angles[a] + "_deg");
      if (idx[n][a] < 0) {
        why = csv + ": no estimate columns";
        return false;
      }
    }
  bool found = false;
  std::vector<double> row;
  std::vector<std::string_view> cells;
  while (std::getline(in, line)) {
    if (line.empty()) break;
    sim::io::split_csv(line, cells);
    row.clear();
    for (const std::string_view c : cells) row.push_back(csv_number(c));
    if (row[0] > t_s + 1e-9) break;
    if (std::isnan(row[static_cast<size_t>(idx[0][0])])) continue;
    t_row = row[0];
    for (int n = 0; n < 2; ++n) {
      const double r = row[static_cast<size_t>(idx[n][0])] * kDegToRad;
      const double p = row[static_cast<size_t>(idx[n][1])] * kDegToRad;
      const double y = row[static_cast<size_t>(idx[n][2])] * kDegToRad;
      q[static_cast<size_t>(n)] = Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX());
    }
    found = true;
  }
  if (!found) why = csv + ": no estimate at or before " + std::to_string(t_s) + " s";
  return found;
}

}  // namespace

bool render_run_still(const std::string& run_dir, double t_s, const std::string& png_path,
                      std::string& why) {
  try {
    const Scenario sc = load_scenario(run_dir + "/scenario.toml");
    const int64_t total = sim::TruthGenerator(sc.truth).total_samples();
    const double end_s = static_cast<double>(total - 1) / sc.truth.rate_hz;
    const double want = t_s < 0.0 ? end_s : std::min(t_s, end_s);
    sim::render::EstimateQ q;
    double t_row = 0.0;
    if (!estimate_at(run_dir + "/series.csv", want, q, t_row, why)) return false;
    // Truth at the estimate row's time: the first sample at or after it. The run's truth.csv
    // holds the samples of series.csv's rows exactly (shortest round-trip numbers); its row is
    // that sample when the sample before it is earlier, else the physics runs again.
    sim::TruthSample s;
    const double period_s = 1.0 / sc.truth.rate_hz;
    bool from_csv = false;
    if (std::filesystem::exists(run_dir + "/truth.csv")) {
      sim::TruthCsvReader csv(run_dir + "/truth.csv");
      while (csv.next(s))
        if (static_cast<double>(s.t_ns) * 1e-9 >= t_row - 1e-9) {
          from_csv = s.k == 0 || static_cast<double>(s.k - 1) * period_s < t_row - 1e-9;
          break;
        }
    }
    if (!from_csv) {
      sim::TruthGenerator gen(sc.truth);
      while (gen.next(s))
        if (static_cast<double>(s.t_ns) * 1e-9 >= t_row - 1e-9) break;
    }
    sim::render::Image img;
    if (sc.truth.scene == sim::SceneKind::kRig) {
      sim::render::RigView view(sc.truth.rig, sc.truth.scene_options, 640, 480);
      img = view.render(s, &q, sim::render::Camera::rig_default());
    } else {
      const models::ArmModel arm = models::load_arm_urdf(sc.truth.arm_urdf_path);
      sim::render::ArmView view(arm, sc.truth.scene_options, 640, 480);
      img = view.render(s, &q, sim::render::Camera::arm_default());
    }
    sim::render::write_png(png_path, img);
    return true;
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
}

#else

bool render_run_still(const std::string&, double, const std::string&, std::string& why) {
  why = "this build has no renderer (armtwin::sim_render was not built)";
  return false;
}

#endif

}  // namespace armtwin::experiments::suite
