// The fuzz target's check, compiled with the project's compiler: every file in corpus/ (the seeds
// and any input the fuzzer once broke the receiver with) must keep passing in the normal suite.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/experiments/twin/fuzz/ingest_fuzz_check.hpp"
#include "tests/experiments/twin/fuzz/seeds.hpp"
#include "tests/support/fuzz_corpus.hpp"

namespace armtwin::experiments::twin::fuzz {
namespace {

const std::filesystem::path kCorpus = ARMTWIN_TWIN_FUZZ_CORPUS;

std::vector<uint8_t> read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(IngestFuzzCorpus, GivenEveryCorpusFileWhenReplayedThenEveryInvariantHolds) {
  const auto files = test::expect_corpus_passes(kCorpus, check_ingest);
  EXPECT_GE(files.size(), 5u);
}

TEST(IngestFuzzCorpus, GivenTheSeedGeneratorWhenRunThenTheCommittedSeedsAreItsOutput) {
  for (const auto& [name, bytes] : make_seeds()) {
    EXPECT_EQ(read_file(kCorpus / name), bytes) << name << ": regenerate with make_seeds";
    EXPECT_EQ(check_ingest(bytes.data(), bytes.size()), "") << name;
  }
}

TEST(IngestFuzzCheck, GivenTheDamagedStreamWhenModelledThenTheCountsAreTheOnesWorkedOutByHand) {
  // The reference model itself, against the counts written beside each piece in seeds.hpp.
  const std::vector<uint8_t> s = seeds::damaged_stream();
  const IngestCounters c = expected_counters(s);
  EXPECT_EQ(c.link.frames, 12u);  // 8 host, 3 Euler, 1 sync
  EXPECT_EQ(c.link.garbage_bytes, 3u + 3u + 43u + 29u + 49u + 1u);
  EXPECT_EQ(c.link.bad_header, 1u);
  EXPECT_EQ(c.link.crc_errors, 1u);
  EXPECT_EQ(c.link.truncated, 2u);
  EXPECT_EQ(c.link.lost, 1u);
  EXPECT_EQ(c.link.out_of_order, 1u);
  EXPECT_EQ(c.accepted, 6u);
  EXPECT_EQ(c.rejected, 2u);
  EXPECT_EQ(c.other_types, 4u);
  EXPECT_EQ(c.gaps, 1u);
  EXPECT_EQ(c.longest_gap_us, 10000);
  EXPECT_EQ(c.time_backwards, 1u);

  // And the real ingest, in one push, gives the same.
  Ingest ingest(nullptr);
  ingest.push(s.data(), s.size(), 0);
  ingest.finish();
  EXPECT_EQ(diff_counters(ingest.counters(), c), "");
}

TEST(IngestFuzzCheck, GivenZeroedCrcsWhenTheHarnessRepairsThemThenHostileContentsAreRejected) {
  std::vector<uint8_t> s = seeds::hostile_stream();
  EXPECT_EQ(expected_counters(s).link.frames, 0u);  // as sent: every CRC wrong
  repair_crcs(s);
  const IngestCounters c = expected_counters(s);
  EXPECT_EQ(c.link.frames, 6u);
  EXPECT_EQ(c.rejected, 3u);  // NaN quaternion, infinite angle, norm 1.06
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.other_types, 2u);
}

}  // namespace
}  // namespace armtwin::experiments::twin::fuzz
