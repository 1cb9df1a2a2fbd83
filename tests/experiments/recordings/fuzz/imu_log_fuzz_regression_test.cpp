// The log fuzz target's check with the project's compiler (and under ASan/UBSan in the sanitized
// build): every file in corpus/ (the seeds and any input that once broke the readers) must keep
// passing in the normal suite.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "tests/experiments/recordings/fuzz/imu_log_fuzz_check.hpp"
#include "tests/support/fuzz_corpus.hpp"
#include "tests/support/fuzz_files.hpp"

namespace armtwin::experiments::fuzz {
namespace {

std::string check_text(const std::string& text) {
  return check_imu_log(reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

TEST(ImuLogFuzzCorpus, GivenEveryCorpusFileWhenReadThenTheReadersKeepTheirContract) {
  const auto files = test::expect_corpus_passes(ARMTWIN_IMU_LOG_FUZZ_CORPUS, check_imu_log);
  EXPECT_GE(files.size(), 5u);
}

TEST(ImuLogFuzzCheck, GivenAHeaderWithoutTheTimeColumnWhenReadManyTimesThenNoFileStaysOpen) {
  // GIVEN a log whose header lacks t_s: the reader's constructor throws
  const std::string text = "time,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,0,0,0,0,0,9.8\n";
  // WHEN read more often than a process may have files open (1024 by default)
  const int fd = test::lowest_free_fd();
  for (int i = 0; i < 1100; ++i) ASSERT_EQ(check_text(text), "");
  // THEN every file was closed
  EXPECT_EQ(test::lowest_free_fd(), fd);
}

TEST(ImuLogFuzzCheck, GivenTwoGoodRowsWithAFormatWhenCheckedThenAcceptedAndValid) {
  const std::string text =
      "[columns]\nmag = []\nreference = []\nscored = \"\"\n[units]\ngyro = \"1 deg/s\"\n---\n"
      "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,1,2,3,0,0,9.8\n0.01,1,2,3,0,0,9.8\n";
  EXPECT_EQ(check_text(text), "");
  const std::string path = test::fuzz_scratch_path("good.csv");
  const std::string csv = text.substr(text.find("---\n") + 4);
  test::write_scratch(path, csv.data(), csv.size());
  ImuLogFormat f = broad_format();
  f.mag[0].clear();
  f.reference[0].clear();
  f.scored.clear();
  const ImuLog log = read_imu_log(path, f);
  EXPECT_EQ(check_log(log), "");
  ImuLog broken = log;
  broken.rows[1].omega_S.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_log(broken), "row 1 (line 3): gyro not finite");
}

TEST(ImuLogFuzzCheck, GivenAReflectedAxesFormatWhenCheckedThenTheCheckRejectsIt) {
  ImuLogFormat f = broad_format();
  EXPECT_EQ(check_format(f), "");
  f.axes[2] = {-1, 2};
  EXPECT_EQ(check_format(f), "the axes are not a rotation");
}

}  // namespace
}  // namespace armtwin::experiments::fuzz
