// Shared fixtures of the twin tests: host frames, temporary directories, a short elbow scenario.
#pragma once

#include "experiments/scenario/scenario.hpp"
#include "firmware/link/frames.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace armtwin::experiments::twin::testing {

inline std::vector<uint8_t> host_frame(uint16_t seq, uint32_t t_us,
                                       const firmware::link::HostJointPayload& p = {}) {
  namespace link = firmware::link;
  std::vector<uint8_t> out(link::frame_bytes(link::FrameType::kHostJoint));
  link::FrameHeader h;
  h.type = link::FrameType::kHostJoint;
  h.seq = seq;
  h.t_us = t_us;
  out.resize(link::encode(h, p, out.data()));
  return out;
}

// A fresh directory under the system's temp dir, named after the running test.
inline std::filesystem::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() /
                   (std::string("armtwin_twin_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The elbow bends 0 -> 60 deg at 30 deg/s after 1.5 s at rest (boot and calibration), then holds:
// 4 s in all. Written to `dir` so that its path can be copied into recordings.
inline Scenario elbow_scenario(const std::filesystem::path& dir) {
  const std::string text = R"([scenario]
name = "twin_elbow"
seed = 7
[truth]
scene = "arm"
[motion]
kind = "elbow_ramp"
rate = "30 deg/s"
from = "0 deg"
to = "60 deg"
hold_before = "1.5 s"
hold_after = "0.5 s"
[fusion]
level_calibration = true
)";
  const auto path = dir / "twin_elbow.toml";
  std::ofstream(path) << text;
  return load_scenario(path.string());
}

}  // namespace armtwin::experiments::twin::testing
