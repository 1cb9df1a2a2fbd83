// The URDF fuzz target's check with the project's compiler (and under ASan/UBSan in the sanitized
// build): every file in corpus/ (the seeds and any input that once broke the reader) must keep
// passing in the normal suite.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "tests/models/fuzz/urdf_fuzz_check.hpp"
#include "tests/support/fuzz_corpus.hpp"
#include "tests/support/fuzz_files.hpp"
#include "tests/support/test_files.hpp"

// urdfdom 3.0 leaks parts of a model it gives up on (inside urdf::parseURDF, not armtwin's code);
// the sanitized build's leak check would otherwise fail this test on such corpus files.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:liburdfdom_model\n";
}

namespace armtwin::models::fuzz {
namespace {

std::string shipped_arm_urdf() {
  return test::read_test_file(std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf");
}

TEST(UrdfFuzzCorpus, GivenEveryCorpusFileWhenParsedThenTheReaderKeepsItsContract) {
  const auto files = test::expect_corpus_passes(ARMTWIN_URDF_FUZZ_CORPUS, check_urdf);
  EXPECT_GE(files.size(), 3u);
}

TEST(UrdfFuzzCheck, GivenTheShippedArmWhenCheckedThenItIsAcceptedAndValid) {
  const std::string text = shipped_arm_urdf();
  const ArmModel arm = parse_arm_urdf(text, kSource);
  EXPECT_EQ(check_model(arm), "");
}

TEST(UrdfFuzzCheck, GivenAUtf8SequenceCutShortAtTheEndWhenParsedThenModelErrorNamesTheByte) {
  // GIVEN the shipped arm with a three-byte sequence's first byte as its last byte (TinyXML would
  // step two bytes past the end of the text)
  const std::string text = shipped_arm_urdf();
  const std::string urdf = text + "\xE2";
  // WHEN parsed THEN a ModelError names the line and the byte
  try {
    parse_arm_urdf(urdf, kSource);
    FAIL() << "accepted";
  } catch (const ModelError& e) {
    const int lines = static_cast<int>(std::count(urdf.begin(), urdf.end(), '\n'));
    EXPECT_EQ(std::string(e.what()), kSource + ":" + std::to_string(lines + 1) + ": byte " +
                                         std::to_string(urdf.size() - 1) +
                                         " is not UTF-8 text (a URDF is XML in UTF-8)");
  }
  // AND valid multi-byte text (a comment in German) is still read
  const std::string umlaut = text + "<!-- Unterarm, L\xC3\xA4nge -->\n";
  EXPECT_EQ(check_model(parse_arm_urdf(umlaut, kSource)), "");
}

TEST(UrdfFuzzCheck, GivenAnInfiniteSegmentLengthWhenCheckedThenTheCheckNamesIt) {
  // The check itself must be able to fail: a model as the reader returns it, with one value broken.
  const std::string text = shipped_arm_urdf();
  ArmModel arm = parse_arm_urdf(text, kSource);
  arm.forearm.length_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_model(arm), "segment forearm: length not finite and above 5 cm");
  arm = parse_arm_urdf(text, kSource);
  arm.all_joints[0].X_PJ.linear() *= 2.0;
  EXPECT_NE(check_model(arm).find("not orthonormal"), std::string::npos);
}

}  // namespace
}  // namespace armtwin::models::fuzz
