// The fusion parameters a tune finds, as a file (best.toml: a [fusion] table) and as the C++
// header the firmware build compiles in (ARMTWIN_FUSION_PARAMS, docs/tuning.md "Into the
// firmware"). One reader for the keys that a scenario's [fusion] and best.toml share, so the
// runner, `--fusion FILE` and the firmware build read a file the same way.
#pragma once

#include "experiments/scenario/toml_reader.hpp"
#include "fusion/mahony_ekf.hpp"

#include <string>

namespace armtwin::experiments::tuning {

// Reads the [fusion] keys of `f` (each optional; docs/fusion.md "Keys") into p: `preset`
// ("robust", the defaults, or "paper") first, then the gains, gates, robust parts and EKF noise.
// A value that is not finite, a negative gain, time or tolerance, a non-positive covariance or
// a band whose minimum exceeds its maximum is an error naming file, line and key.
void read_fusion_gains(TableReader& f, fusion::MahonyEkfParams<float>& p);

// A file with one [fusion] table of those keys and nothing else; applies it to p. Throws
// ScenarioError naming file, line and key.
void read_fusion_file(const std::string& path, fusion::MahonyEkfParams<float>& p);

// Header text defining armtwin::firmware::node::build_fusion_params(): the defaults of
// fusion::MahonyEkfParams with the values of `p` that differ from them, as exact hex-float
// literals. `source` names the file in the header's comment ("" for none).
std::string fusion_params_header(const fusion::MahonyEkfParams<float>& p,
                                 const std::string& source);

}  // namespace armtwin::experiments::tuning
