// What `armtwin render` draws for an input: a run directory of `armtwin run` (truth.csv, with
// series.csv as the estimate and the run's scenario.toml for mounts, rig and URDF), a twin
// recording (mirror.csv, the arm fitted to the frames, with frames.csv, the received attitudes,
// as the estimate), or a truth CSV alone (no estimate).
#pragma once

#include "sim/render/render_job.hpp"

#include <string>

namespace armtwin::experiments::twin {

// The render job of `input`: the files to draw and the scene, the ghost's columns `method`_
// ("after" or "before"), into `out_dir` (empty: <dir>/render, or render/ beside the CSV). The
// job's other fields keep their defaults.
sim::render::RenderJob render_job_for(const std::string& input, const std::string& method,
                                      const std::string& out_dir);

}  // namespace armtwin::experiments::twin
