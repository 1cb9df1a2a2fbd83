// A scenario file: one experiment's truth (scene, mounts, motion, field), how the nodes are worn,
// the disturbances their chips sense on top of it, and its seed. Text in TOML, every quantity with
// its unit; see docs/scenarios.md for the keys and docs/world.md for the disturbances.
#pragma once

#include "sim/io/toml_reader.hpp"
#include "sim/truth/truth_generator.hpp"
#include "sim/world/disturbances.hpp"
#include "sim/world/wear.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace armtwin::experiments {

// experiments/ reads every file through sim/io's reader; a bad file's what() reads
// "FILE:LINE:COL: key 'a.b': why".
using ScenarioError = sim::io::ConfigError;
using sim::io::accepted_units;
using sim::io::Dimension;
using sim::io::parse_quantity;
using sim::io::parse_toml_file;
using sim::io::parse_toml_text;
using sim::io::si_unit;
using sim::io::TableReader;

struct Scenario {
  std::string path;         // the file it was read from
  std::string name;         // [scenario] name, default: the file's stem
  std::string description;  // [scenario] description
  uint64_t seed = 1;        // [scenario] seed: every random stream of the run derives from it
  sim::TruthConfig truth;
  sim::world::DisturbanceParams disturbances;  // [disturbances]; default: none
  // [wear]: the nodes worn on the arm (misalignment, soft tissue, slip, calibration on a table);
  // absent: each node is its segment site, calibrated in place.
  std::optional<sim::world::WearParams> wear;
  toml::table source;  // the parsed file, kept for later stages (sensors, fusion) and for records
};

// The longest run a scenario may ask for [s]: one day (docs/scenarios.md). Every time of the
// truth, the motion, the wear and the disturbances lies within it.
inline constexpr double kMaxRunDurationS = 86400.0;

// How long the run lasts [s]: [scenario] duration if given, else the motion's natural length.
double run_duration_s(const Scenario& sc);

// Reads and validates a scenario file: unknown keys, wrong units, joint angles outside the arm's
// limits and impossible motions throw ScenarioError naming the file, line and key.
Scenario load_scenario(const std::string& path);

// The same from TOML text; `path` names it in errors and resolves relative model paths.
Scenario parse_scenario(std::string_view toml_text, const std::string& path);

}  // namespace armtwin::experiments
