// The Kalibr imu.yaml fuzz target's check with the project's compiler (and under ASan/UBSan in
// the sanitized build): every file in corpus/ (Kalibr's own layouts as seeds and any input that
// once broke the reader) must keep passing in the normal suite.
#include <gtest/gtest.h>

#include <string>

#include "tests/sim/sensors/fuzz/kalibr_fuzz_check.hpp"
#include "tests/support/fuzz_corpus.hpp"
#include "tests/support/fuzz_files.hpp"

namespace armtwin::sim::sensors::fuzz {
namespace {

TEST(KalibrFuzzCorpus, GivenEveryCorpusFileWhenParsedThenTheReaderKeepsItsContract) {
  const auto files = test::expect_corpus_passes(ARMTWIN_KALIBR_FUZZ_CORPUS, check_kalibr_text);
  EXPECT_GE(files.size(), 4u);
}

TEST(KalibrFuzzCheck, GivenAnAcceptedFileWithABrokenFigureWhenCheckedThenTheCheckNamesIt) {
  // The check itself must be able to fail: a file as the reader returns it, one figure broken.
  const std::string text =
      "gyroscope_noise_density: 1.6968e-04\ngyroscope_random_walk: 1.9393e-05\n"
      "accelerometer_noise_density: 2.0e-3\naccelerometer_random_walk: 3.0e-3\n";
  Icm20602Params p = parse_kalibr_imu_yaml(text, kKalibrPath);
  EXPECT_EQ(check_kalibr_params(p), "");
  p.gyro.noise_density = -1.0;
  EXPECT_NE(check_kalibr_params(p), "");
}

}  // namespace
}  // namespace armtwin::sim::sensors::fuzz
