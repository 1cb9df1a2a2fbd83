#include "experiments/twin/render_input.hpp"

#include "experiments/scenario/scenario.hpp"
#include "experiments/twin/recording.hpp"
#include "sim/io/data_dir.hpp"

#include <filesystem>

namespace armtwin::experiments::twin {

sim::render::RenderJob render_job_for(const std::string& input, const std::string& method,
                                      const std::string& out_dir) {
  namespace fs = std::filesystem;
  sim::render::RenderJob job;
  if (fs::is_directory(input)) {
    const fs::path dir(input);
    // A twin recording: the MuJoCo arm fitted to the frames is drawn solid, the received node
    // attitudes as the ghost. A run: the truth and its estimate.
    const bool twin = fs::exists(dir / kMirrorFile) && fs::exists(dir / kFramesFile);
    job.truth_csv = (dir / (twin ? kMirrorFile : "truth.csv")).string();
    job.estimate_csv = (dir / (twin ? kFramesFile : "series.csv")).string();
    job.estimate_prefix = method + "_";
    job.out_dir = out_dir.empty() ? (dir / "render").string() : out_dir;
    // The run's own scene: mounts, rig axis, the subject's URDF.
    if (!twin || fs::exists(dir / kScenarioFile)) {
      const Scenario sc = load_scenario((dir / kScenarioFile).string());
      job.scene = sc.truth.scene_options;
      job.rig = sc.truth.rig;
      job.arm_urdf = sc.truth.arm_urdf_path;
    } else {
      job.arm_urdf = sim::io::data_path("models/arm.urdf");
    }
  } else {
    job.truth_csv = input;
    job.arm_urdf = sim::io::data_path("models/arm.urdf");
    job.out_dir = out_dir.empty() ? (fs::path(input).parent_path() / "render").string() : out_dir;
  }
  return job;
}

}  // namespace armtwin::experiments::twin
