#include "experiments/cli/render_command.hpp"

#include "experiments/cli/common_options.hpp"
#include "experiments/twin/render_input.hpp"
#include "sim/render/render_job.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>

namespace armtwin::experiments::cli {

void register_render_command(CLI::App& app, AddAction add) {
  struct Opts {
    std::string input, out, method = "after", json;
    int every = 4;
    bool no_mp4 = false, no_frames = false, quiet = false;
    double still_s = -1.0;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand(
      "render",
      "Render a run directory (from `armtwin run`: the true arm, with the firmware's estimate as a "
      "translucent ghost), a twin recording (from `armtwin twin`: the mirrored arm, with the "
      "received node attitudes as the ghost) or a truth CSV (from `armtwin truth`) offscreen: PNG "
      "frames and an MP4.");
  sub->add_option("input", o->input,
                  "Run directory (truth.csv, series.csv, scenario.toml), twin recording (mirror.csv, "
                  "frames.csv) or a truth CSV")
      ->required()
      ->check(CLI::ExistingPath);
  add_out_option(sub, o->out, "Output directory (default: <run>/render or beside the CSV)");
  add_quiet_flag(sub, o->quiet, "Print nothing but errors");
  add_json_option(sub, o->json, "Also write what was rendered (frames, seconds, paths) here");
  sub->add_option("--method", o->method,
                  "Estimate drawn as the ghost: after (Mahony-EKF) or before (Mahony)")
      ->check(CLI::IsMember({"after", "before"}))
      ->capture_default_str();
  sub->add_option("--every", o->every,
                  "One frame every N rows of the truth CSV (a run's is 100 Hz)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--no-mp4", o->no_mp4, "Write PNG frames only");
  sub->add_flag("--no-frames", o->no_frames, "Write the MP4 only");
  sub->add_option("--still", o->still_s, "Instead, write one PNG (still.png) at this time [s]");
  add(sub, [o] {
    namespace fs = std::filesystem;
    sim::render::RenderJob job = twin::render_job_for(o->input, o->method, o->out);
    job.every_n = o->every;
    job.mp4 = !o->no_mp4;
    job.png_frames = !o->no_frames;
    if (o->still_s >= 0) {
      const std::string png = job.out_dir + "/still.png";
      fs::create_directories(job.out_dir);
      sim::render::render_still(job, o->still_s, png);
      write_json_file(o->json, nlohmann::json{{"still", png}, {"t_s", o->still_s}}.dump(2));
      if (!o->quiet) std::printf("wrote %s\n", png.c_str());
      return 0;
    }
    const auto r = sim::render::run_render_job(job);
    write_json_file(o->json, nlohmann::json{{"frames", r.frames},
                                            {"render_s", r.render_seconds},
                                            {"frames_dir", r.frames_dir},
                                            {"mp4", r.mp4_path},
                                            {"video_fps", r.video_fps}}
                                 .dump(2));
    if (o->quiet) return 0;
    std::printf("rendered %lld frames in %.2f s (%.1f fps)\n", static_cast<long long>(r.frames),
                r.render_seconds, r.render_seconds > 0 ? r.frames / r.render_seconds : 0.0);
    if (!r.frames_dir.empty()) std::printf("wrote %s/\n", r.frames_dir.c_str());
    if (!r.mp4_path.empty())
      std::printf("wrote %s (%.1f fps video)\n", r.mp4_path.c_str(), r.video_fps);
    return 0;
  });
}

}  // namespace armtwin::experiments::cli
