// What the tuning tests share: the short arm scenarios their streams are recorded from, and a
// fixture holding one recorded stream for a whole test suite.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "experiments/runner/run_config.hpp"
#include "experiments/scenario/scenario.hpp"
#include "experiments/tuning/sensor_stream.hpp"

namespace armtwin::experiments::tuning::testing {

// The arm still for `hold_before`, its elbow bending at 60 deg/s from 0 to `to`, then still for
// `hold_after`; scored from 1.3 s on.
inline std::string elbow_ramp_scenario(const std::string& name, int seed, const std::string& to,
                                       const std::string& hold_before,
                                       const std::string& hold_after) {
  return "[scenario]\nname = \"" + name + "\"\nseed = " + std::to_string(seed) +
         "\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"elbow_ramp\"\nrate = \"60 deg/s\"\n"
         "from = \"0 deg\"\nto = \"" +
         to + "\"\nhold_before = \"" + hold_before + "\"\nhold_after = \"" + hold_after +
         "\"\n[scoring]\nwindow = [\"1.3 s\", \"10 s\"]\n";
}

// 3.2 s of the arm: still for the boot and calibration, then a 60 deg elbow flexion, then still.
// Named "short_elbow".
inline std::string short_elbow_scenario(int seed) {
  return elbow_ramp_scenario("short_elbow", seed, "60 deg", "1.5 s", "0.7 s");
}

// 2.4 s of the arm: a 45 deg elbow bend after 1.4 s still. Named "bend".
inline const std::string kBendScenario =
    "\n" + elbow_ramp_scenario("bend", 4, "45 deg", "1.4 s", "0.5 s");

// A scenario, its run configuration and its recorded sensor stream, made once for every test of
// the suite `Suite` (recording runs the physics for seconds). Suite's SetUpTestSuite calls
// record().
template <typename Suite>
class RecordedStreamTest : public ::testing::Test {
 protected:
  static void record(Scenario sc) {
    sc_ = new Scenario(std::move(sc));
    rc_ = new RunConfig(load_run_config(*sc_));
    stream_ = new SensorStream(record_stream(*sc_, *rc_));
  }
  static void TearDownTestSuite() {
    delete stream_;
    delete rc_;
    delete sc_;
  }
  static inline Scenario* sc_ = nullptr;
  static inline RunConfig* rc_ = nullptr;
  static inline SensorStream* stream_ = nullptr;
};

}  // namespace armtwin::experiments::tuning::testing
