// The scenario fuzz target's check with the project's compiler (and under ASan/UBSan in the
// sanitized build): every file in corpus/ (the shipped scenarios as seeds and any input that once
// broke the reader) must keep passing in the normal suite.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "tests/experiments/scenario/fuzz/scenario_fuzz_check.hpp"
#include "tests/support/fuzz_corpus.hpp"
#include "tests/support/fuzz_files.hpp"
#include "tests/support/test_files.hpp"

// urdfdom 3.0 leaks parts of a model it gives up on (inside urdf::parseURDF, not armtwin's code);
// a scenario may name any file as its URDF.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:liburdfdom_model\n";
}

namespace armtwin::experiments::fuzz {
namespace {

TEST(ScenarioFuzzCorpus, GivenEveryCorpusFileWhenParsedThenTheReaderKeepsItsContract) {
  const auto files = test::expect_corpus_passes(ARMTWIN_SCENARIO_FUZZ_CORPUS, check_scenario_text);
  EXPECT_GE(files.size(), 19u);
}

TEST(ScenarioFuzzCheck, GivenEveryShippedScenarioWhenParsedThenItIsAcceptedAndRunnable) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(ARMTWIN_SOURCE_DIR) +
                                                           "/experiments/scenarios")) {
    if (e.path().extension() != ".toml") continue;
    const Scenario sc = parse_scenario(test::read_test_file(e.path().string()), kScenarioPath);
    EXPECT_EQ(check_scenario(sc), "") << e.path();
    ++n;
  }
  EXPECT_GE(n, 19);
}

TEST(ScenarioFuzzCheck, GivenABrokenAcceptedScenarioWhenCheckedThenTheCheckNamesIt) {
  // The check itself must be able to fail: a scenario as the reader returns it, one value broken.
  const std::string text = "[scenario]\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"rest\"\n";
  Scenario sc = parse_scenario(text, kScenarioPath);
  EXPECT_EQ(check_scenario(sc), "");
  sc.truth.control_bandwidth_hz = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_scenario(sc), "control_bandwidth not finite and positive");
  sc = parse_scenario(text, kScenarioPath);
  sc.truth.scene_options.forearm.offset_m.y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_scenario(sc), "a node mount is not finite");
}

}  // namespace
}  // namespace armtwin::experiments::fuzz
