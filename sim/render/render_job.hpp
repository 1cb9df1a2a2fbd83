// Renders a truth CSV (sim/truth/truth_io.hpp), optionally with an estimate CSV as the ghost, to a
// PNG frame sequence and/or an MP4: the body of `armtwin render`.
//
// Estimate CSV: a header row naming at least a time column ("t_ns" [ns] or "t_s" [s]) and
// <prefix>ua_qw, <prefix>ua_qx, <prefix>ua_qy, <prefix>ua_qz, <prefix>fa_qw ... <prefix>fa_qz
// (q_WS of the upper-arm and forearm nodes, w-x-y-z); other columns are ignored, so a truth CSV
// is itself a valid estimate CSV. Rows in increasing time; each truth frame shows the latest
// estimate at or before its time (zero-order hold), none before the first estimate.
#pragma once

#include "models/scene.hpp"
#include "sim/render/arm_view.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace armtwin::sim::render {

struct EstimateRow {
  int64_t t_ns = 0;
  EstimateQ q_WS;
};

// Throws std::runtime_error naming the file, line and column.
std::vector<EstimateRow> read_estimate_csv(const std::string& path,
                                           const std::string& column_prefix = "");

// Latest row at or before t_ns in time-sorted rows; nullptr if none.
const EstimateRow* estimate_at(const std::vector<EstimateRow>& rows, int64_t t_ns);

struct RenderJob {
  std::string truth_csv;                     // required
  std::string estimate_csv;                  // empty: truth only
  std::string estimate_prefix;               // column prefix in estimate_csv ("after_" ...)
  std::string out_dir;                       // created if absent
  int every_n = 40;                          // a frame every N truth samples (1 kHz / 40 = 25 fps)
  bool png_frames = true;                    // <out_dir>/frames/frame_000000.png ...
  bool mp4 = true;                           // <out_dir>/render.mp4
  int width = 640, height = 480;             // [px], even
  std::optional<Camera> camera;              // unset: Camera::arm_default() / rig_default()
  std::string arm_urdf = "models/arm.urdf";  // arm truths (relative to the working directory)
  models::SceneOptions scene;                // node mounts used for the truth
  models::RigParams rig;                     // rig truths (joint "rig_axis")
  RenderOptions render;
};

struct RenderJobResult {
  int64_t frames = 0;           // frames rendered
  int64_t truth_rows = 0;       // truth samples read
  std::string mp4_path;         // empty unless mp4
  std::string frames_dir;       // empty unless png_frames
  double video_fps = 0.0;       // frames per second of the MP4 (1 / (every_n * sample period))
  double render_seconds = 0.0;  // wall time spent in rendering alone [s]
};

// Throws on bad input (files named) or when rendering / ffmpeg fails.
RenderJobResult run_render_job(const RenderJob& job);

// One PNG of the truth sample nearest to t_s (clamped to the file), with the estimate if given.
void render_still(const RenderJob& job, double t_s, const std::string& png_path);

// CLI entry: returns 0 on success; prints the error to stderr and returns 1 on failure.
int render_truth_csv(const std::string& truth_csv, const std::string& estimate_csv_or_empty,
                     const std::string& out_dir, int every_n, bool mp4, const Camera& camera);
int render_truth_csv(const std::string& truth_csv, const std::string& estimate_csv_or_empty,
                     const std::string& out_dir, int every_n, bool mp4);  // default camera

}  // namespace armtwin::sim::render
