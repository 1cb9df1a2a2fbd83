// What the runner's tests (and the suite's, which run the runner) share: the scenario texts of a
// resting arm and of the rig's swings.
#pragma once

#include <string>

#include "experiments/scenario/scenario.hpp"

namespace armtwin::experiments::testing {

// A resting arm of `seconds`, read as file <source dir>/<name>.toml; `extra` starts on line 9.
inline Scenario resting_arm(const std::string& name, int seed, double seconds,
                            const std::string& extra) {
  const std::string text = "[scenario]\nname = \"" + name + "\"\nseed = " + std::to_string(seed) +
                           "\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"rest\"\nduration = \"" +
                           std::to_string(seconds) + " s\"\n" + extra;
  return parse_scenario(text, std::string(ARMTWIN_SOURCE_DIR) + "/" + name + ".toml");
}

// The rig and its motion: two 30 deg swings about y after 1.5 s still ([truth.rig], [motion]).
inline constexpr const char* kRigSwingsAboutY = R"([truth.rig]
axis = "y"
[motion]
kind = "rig_swing"
amplitude = "30 deg"
cycles = 2
dwell = "0.5 s"
lead_in = "1.5 s"
)";

}  // namespace armtwin::experiments::testing
