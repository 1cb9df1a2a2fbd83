// Shared by the web view's tests: synthetic frames for a LiveFeed, a view on a free port, and a
// JSON GET checked for its status and type.
#pragma once

#include "experiments/twin/live_feed.hpp"
#include "experiments/twin/web/web_view.hpp"

#include <httplib.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace armtwin::experiments::twin {

constexpr double kDegToRad = 0.017453292519943295;

// Frame `index` of a 500 Hz stream holding the given joint angles [deg].
inline TwinSample synthetic_sample(uint64_t index, double elbow_deg, double pronation_deg = 0.0,
                                   double carrying_deg = 0.0) {
  TwinSample s;
  s.index = index;
  s.seq = static_cast<uint16_t>(index);
  s.t_device_us = 1000000 + 2000 * static_cast<int64_t>(index);
  s.frame.joint_relative[0] = static_cast<float>(pronation_deg * kDegToRad);
  s.frame.joint_relative[1] = static_cast<float>(-elbow_deg * kDegToRad);  // flexion = -b
  s.frame.joint_relative[2] = static_cast<float>(carrying_deg * kDegToRad);
  s.frame.joint_paper[1] = s.frame.joint_relative[1];
  return s;
}

inline WebViewParams any_port() {
  WebViewParams p;
  p.port = 0;
  return p;
}

inline nlohmann::json get_json(httplib::Client& cli, const std::string& path,
                               int expect_status = 200) {
  const auto res = cli.Get(path);
  if (!res) throw std::runtime_error(path + ": " + httplib::to_string(res.error()));
  EXPECT_EQ(res->status, expect_status) << path << ": " << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << path;
  return nlohmann::json::parse(res->body);
}

}  // namespace armtwin::experiments::twin
