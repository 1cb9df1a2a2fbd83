// What the Kalibr imu.yaml reader (sim/sensors/kalibr_yaml.cpp) must do with any text, shared by
// the libFuzzer target (clang, sanitizers) and the corpus replay in the normal suite (g++): throw
// ParamError naming the file, or return parameters the chip model can run: the four noise
// figures finite and non-negative, and a sample-rate divider the chip has.
#pragma once

#include "sim/sensors/kalibr_yaml.hpp"
#include "tests/support/fuzz_contract.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <typeinfo>

namespace armtwin::sim::sensors::fuzz {

inline const std::string kKalibrPath = "fuzz.yaml";

// "" when the parameters are ones the ICM-20602 model can run; else the first problem.
inline std::string check_kalibr_params(const Icm20602Params& p) {
  for (const double v : {p.gyro.noise_density, p.gyro.random_walk, p.accel.noise_density,
                         p.accel.random_walk})
    if (!(std::isfinite(v) && v >= 0.0)) return "a noise figure is not finite and >= 0";
  if (p.config.smplrt_div < 0 || p.config.smplrt_div > 255) return "SMPLRT_DIV outside 0..255";
  return {};
}

// Runs one input through parse_kalibr_imu_yaml. Returns "" if it kept its contract.
inline std::string check_kalibr_text(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return test::reader_contract<ParamError>(
      "ParamError", "", [&] { return parse_kalibr_imu_yaml(text, kKalibrPath); },
      [](const ParamError& e) -> std::string {
        if (e.file() != kKalibrPath) return "ParamError names " + e.file() + ", not the file";
        if (std::string(e.what()).rfind(kKalibrPath, 0) != 0)
          return std::string("ParamError not naming the file: ") + e.what();
        return {};
      },
      check_kalibr_params);
}

}  // namespace armtwin::sim::sensors::fuzz
