// What the tuning tests share: the short arm scenarios their streams are recorded from.
#pragma once

#include <string>

namespace armtwin::experiments::tuning::testing {

// 3.2 s of the arm: still for the boot and calibration, then a 60 deg elbow flexion at 60 deg/s,
// then still; scored from 1.3 s on. Named "short_elbow".
inline std::string short_elbow_scenario(int seed) {
  return R"([scenario]
name = "short_elbow"
seed = )" +
         std::to_string(seed) +
         R"(
[truth]
scene = "arm"
[motion]
kind = "elbow_ramp"
rate = "60 deg/s"
from = "0 deg"
to = "60 deg"
hold_before = "1.5 s"
hold_after = "0.7 s"
[scoring]
window = ["1.3 s", "10 s"]
)";
}

// 2.4 s of the arm: a 45 deg elbow bend at 60 deg/s after 1.4 s still; scored from 1.3 s on.
// Named "bend".
inline constexpr const char* kBendScenario = R"(
[scenario]
name = "bend"
seed = 4
[truth]
scene = "arm"
[motion]
kind = "elbow_ramp"
rate = "60 deg/s"
from = "0 deg"
to = "45 deg"
hold_before = "1.4 s"
hold_after = "0.5 s"
[scoring]
window = ["1.3 s", "10 s"]
)";

}  // namespace armtwin::experiments::tuning::testing
