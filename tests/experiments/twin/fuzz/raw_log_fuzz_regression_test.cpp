// The raw log fuzz target's check with the project's compiler (and under ASan/UBSan in the
// sanitized build): every file in raw_log_corpus/ (the seeds and any input that once broke the
// reader) must keep passing in the normal suite.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "tests/experiments/twin/fuzz/raw_log_fuzz_check.hpp"
#include "tests/support/fuzz_corpus.hpp"
#include "tests/support/fuzz_files.hpp"

namespace armtwin::experiments::twin::fuzz {
namespace {

// "ATWINRAW", version 1, reserved 0.
std::vector<uint8_t> raw_header() {
  return {'A', 'T', 'W', 'I', 'N', 'R', 'A', 'W', 1, 0, 0, 0, 0, 0, 0, 0};
}

void put_chunk(std::vector<uint8_t>& b, int64_t rx_ns, uint32_t n, uint8_t fill) {
  for (int i = 0; i < 8; ++i)
    b.push_back(static_cast<uint8_t>(static_cast<uint64_t>(rx_ns) >> (8 * i)));
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(n >> (8 * i)));
  b.insert(b.end(), n, fill);
}

TEST(RawLogFuzzCorpus, GivenEveryCorpusFileWhenReadThenTheReaderMatchesTheReference) {
  const auto files = test::expect_corpus_passes(ARMTWIN_RAW_LOG_FUZZ_CORPUS, check_raw_log);
  EXPECT_GE(files.size(), 5u);
}

TEST(RawLogFuzzCheck, GivenAHandMadeLogWhenReferenceReadThenItFindsTheChunksAndTheCut) {
  // GIVEN chunks of 3 and 1 bytes, then a chunk header announcing 9 bytes with only 2 present
  std::vector<uint8_t> b = raw_header();
  put_chunk(b, 10, 3, 0xAA);
  put_chunk(b, 20, 1, 0xBB);
  const std::size_t end = b.size();  // 16 + 15 + 13 = 44
  put_chunk(b, 30, 9, 0xCC);
  b.resize(b.size() - 7);
  // WHEN
  const RawReference r = raw_reference(b.data(), b.size());
  // THEN
  EXPECT_EQ(r.open_error, "");
  ASSERT_EQ(r.chunks.size(), 2u);
  EXPECT_EQ(r.chunks[0].rx_ns, 10);
  EXPECT_EQ(r.chunks[0].bytes, std::vector<uint8_t>(3, 0xAA));
  EXPECT_EQ(r.chunks[1].rx_ns, 20);
  EXPECT_EQ(end, 44u);
  EXPECT_EQ(r.end, 44u);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.bad_chunk_at.has_value());
  EXPECT_EQ(check_raw_log(b.data(), b.size()), "");
}

TEST(RawLogFuzzCheck, GivenANegativeReceiveTimeWhenReadThenTheReaderNamesItsOffset) {
  // GIVEN a good chunk, then one received at -1 ns (no session clock gives that)
  std::vector<uint8_t> b = raw_header();
  put_chunk(b, 10, 3, 0xAA);
  put_chunk(b, -1, 2, 0xBB);
  // THEN the reference stops at the second chunk's header (offset 16 + 15 = 31), and the reader
  // agrees
  const RawReference r = raw_reference(b.data(), b.size());
  ASSERT_TRUE(r.bad_chunk_at.has_value());
  EXPECT_EQ(*r.bad_chunk_at, 31u);
  EXPECT_EQ(check_raw_log(b.data(), b.size()), "");
  const std::string path = test::fuzz_scratch_path("negative.atwr");
  test::write_scratch(path, b.data(), b.size());
  RawLogReader reader(path);
  RawChunk c;
  ASSERT_TRUE(reader.next(c));
  EXPECT_THROW(
      {
        try {
          reader.next(c);
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find(": byte offset 31: receive time -1 ns is negative"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      std::runtime_error);
}

TEST(RawLogFuzzCheck, GivenABadVersionWhenCheckedThenTheReaderMustNameIt) {
  std::vector<uint8_t> b = raw_header();
  b[8] = 2;
  EXPECT_EQ(raw_reference(b.data(), b.size()).open_error, "raw log version 2");
  EXPECT_EQ(check_raw_log(b.data(), b.size()), "");
}

}  // namespace
}  // namespace armtwin::experiments::twin::fuzz
