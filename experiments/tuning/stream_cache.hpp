// The tuner's simulated streams: recorded once per scenario and seed (physics + firmware), saved
// under a name that changes with the scenario's text, loaded on every later run; and the Mahony
// caches that let an EKF-only tune replay only the EKF.
#pragma once

#include "experiments/runner/progress.hpp"
#include "experiments/runner/run_config.hpp"
#include "experiments/tuning/sensor_stream.hpp"
#include "experiments/tuning/tune_definition.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace armtwin::experiments::tuning {

// Runs (physics + firmware) and returns the stream of a scenario with an optional seed override;
// `fusion_file` (apply_fusion_file, run_config.hpp) is applied to both nodes.
SensorStream record_scenario_stream(const std::string& scenario_path, std::optional<uint64_t> seed,
                                    const std::string& fusion_file = "");

// <stem>[_seed<n>]_<FNV-1a of the scenario text>.stream: an edited scenario records anew.
std::string stream_file_name(const StreamRef& r);

// The stream of each ref: loaded from `dir` when its file is there, else recorded and saved
// there; in parallel on `jobs` threads. `quiet`: no "recording" lines. `progress`, if given,
// takes one step per stream and prints the "recording" lines through itself.
std::vector<SensorStream> load_or_record_streams(const std::vector<StreamRef>& refs,
                                                 const std::string& dir, int jobs, bool quiet,
                                                 Progress* progress = nullptr);

// Mahony caches of the streams with their own parameters (all null when the definition tunes a
// Mahony parameter or `on` is false), built in parallel.
using MahonyCaches = std::vector<std::unique_ptr<MahonyCache>>;
MahonyCaches mahony_caches(const TuneDefinition& def, const std::vector<SensorStream>& streams,
                           bool on, int jobs);

}  // namespace armtwin::experiments::tuning
