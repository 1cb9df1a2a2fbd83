#include "experiments/twin/raw_log.hpp"

#include "experiments/twin/byte_source.hpp"
#include "twin_test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace armtwin::experiments::twin {
namespace {

TEST(RawLog, GivenChunksWritten_WhenReadBack_ThenTheSameBytesAndTimesComeOut) {
  // GIVEN
  const auto dir = testing::test_dir();
  const std::string path = (dir / "raw.atwr").string();
  const std::vector<uint8_t> a = {1, 2, 3}, b = {0xA5, 0x5A, 0, 255};
  {
    RawLogWriter w(path);
    w.append(a.data(), a.size(), 1000);
    w.append(b.data(), b.size(), 5);  // times are stored as they are, even going backwards
    // THEN until close only the .part file exists
    EXPECT_TRUE(std::filesystem::exists(path + ".part"));
    EXPECT_FALSE(std::filesystem::exists(path));
    w.close();
  }
  // WHEN
  RawLogReader r(path);
  RawChunk c;
  // THEN
  ASSERT_TRUE(r.next(c));
  EXPECT_EQ(c.rx_ns, 1000);
  EXPECT_EQ(c.bytes, a);
  ASSERT_TRUE(r.next(c));
  EXPECT_EQ(c.rx_ns, 5);
  EXPECT_EQ(c.bytes, b);
  EXPECT_FALSE(r.next(c));
  EXPECT_FALSE(r.truncated());
  // 16 header bytes + 2 chunk headers of 12 + 7 data bytes.
  EXPECT_EQ(std::filesystem::file_size(path), 16u + 24u + 7u);
}

TEST(RawLog, GivenALogCutInTheMiddleOfAChunk_WhenRead_ThenTheCompleteChunksComeOutAndItSaysSo) {
  // GIVEN a session killed mid-write: the .part file ends inside its second chunk
  const auto dir = testing::test_dir();
  const std::string path = (dir / "raw.atwr").string();
  const std::vector<uint8_t> a(40, 7);
  {
    RawLogWriter w(path);
    w.append(a.data(), a.size(), 1);
    w.append(a.data(), a.size(), 2);
    w.close();
  }
  std::filesystem::resize_file(path, 16 + 12 + 40 + 12 + 10);
  // WHEN
  RawLogReader r(path);
  RawChunk c;
  // THEN
  ASSERT_TRUE(r.next(c));
  EXPECT_EQ(c.bytes, a);
  EXPECT_FALSE(r.next(c));
  EXPECT_TRUE(r.truncated());
}

TEST(RawLog, GivenAFileThatIsNotARawLog_WhenOpened_ThenTheErrorNamesTheFile) {
  const auto dir = testing::test_dir();
  const std::string path = (dir / "frames.bin").string();
  std::ofstream(path) << "hello world, not a log";
  EXPECT_FALSE(RawLogReader::is_raw_log(path));
  try {
    RawLogReader r(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(RawLog, GivenAChunkWithAnAbsurdLength_WhenRead_ThenTheErrorNamesTheByteOffset) {
  const auto dir = testing::test_dir();
  const std::string path = (dir / "raw.atwr").string();
  {
    RawLogWriter w(path);
    const uint8_t x = 1;
    w.append(&x, 1, 0);
    w.close();
  }
  {  // the length field of the first chunk, at offset 16 + 8, made 2^31
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(16 + 11);
    f.put(static_cast<char>(0x80));
  }
  RawLogReader r(path);
  RawChunk c;
  try {
    r.next(c);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("byte offset 16"), std::string::npos) << e.what();
  }
}

TEST(FileSource, GivenAPlainCapture_WhenRead_ThenItIsStampedAtTheBaudRate) {
  // GIVEN 4096 + 904 bytes of a plain capture at 1 Mbaud (10 us per byte)
  const auto dir = testing::test_dir();
  const std::string path = (dir / "capture.bin").string();
  std::ofstream(path, std::ios::binary) << std::string(5000, 'x');
  FileSource src(path, 0.0, 1000000);
  std::vector<uint8_t> buf;
  int64_t rx_ns = 0;
  // WHEN / THEN: each block is stamped with the arrival time of its last byte
  ASSERT_EQ(src.read(buf, 10, rx_ns), ReadStatus::kData);
  EXPECT_EQ(buf.size(), 4096u);
  EXPECT_EQ(rx_ns, 4096 * 10'000);
  ASSERT_EQ(src.read(buf, 10, rx_ns), ReadStatus::kData);
  EXPECT_EQ(buf.size(), 904u);
  EXPECT_EQ(rx_ns, 5000 * 10'000);
  EXPECT_EQ(src.read(buf, 10, rx_ns), ReadStatus::kEnd);
  EXPECT_FALSE(src.is_raw_log());
}

TEST(FileSource, GivenAPausedRawLog_WhenReplayedInRealTime_ThenThePauseIsWaitedOutInTimeouts) {
  // GIVEN a raw log with chunks received at 0 and 300 ms
  const auto dir = testing::test_dir();
  const std::string path = (dir / "raw.atwr").string();
  {
    RawLogWriter w(path);
    const uint8_t a = 1, b = 2;
    w.append(&a, 1, 0);
    w.append(&b, 1, 300'000'000);
    w.close();
  }
  // WHEN replayed at 1x with reads of at most 50 ms (the test's clock starts first, so it can
  // only be ahead of the source's own)
  SessionClock clock;
  FileSource src(path, 1.0, 921600);
  std::vector<uint8_t> buf;
  int64_t rx_ns = 0;
  ASSERT_EQ(src.read(buf, 50, rx_ns), ReadStatus::kData);
  EXPECT_EQ(rx_ns, 0);
  int timeouts = 0;
  ReadStatus st;
  while ((st = src.read(buf, 50, rx_ns)) == ReadStatus::kTimeout) ++timeouts;
  // THEN the second chunk came no earlier than its time, after several timeouts (the caller
  // stayed in control during the pause), and then the log ended
  ASSERT_EQ(st, ReadStatus::kData);
  EXPECT_EQ(rx_ns, 300'000'000);
  EXPECT_EQ(buf, std::vector<uint8_t>{2});
  EXPECT_GE(clock.now_ns(), 300'000'000);
  EXPECT_GE(timeouts, 3);
  EXPECT_EQ(src.read(buf, 50, rx_ns), ReadStatus::kEnd);
}

TEST(FileSource, GivenATinySpeed_WhenReplayed_ThenTheNextChunkIsDueAsGoodAsNever) {
  // GIVEN a raw log with a chunk at 1 s, replayed at 1e-300 times real time (its due time,
  // 1e309 ns, lies past int64's range)
  const auto dir = testing::test_dir();
  const std::string path = (dir / "raw.atwr").string();
  {
    RawLogWriter w(path);
    const uint8_t a = 1;
    w.append(&a, 1, 1'000'000'000);
    w.close();
  }
  FileSource src(path, 1e-300, 921600);
  std::vector<uint8_t> buf;
  int64_t rx_ns = 0;
  // WHEN read with a 1 ms timeout THEN it times out (and UBSan sees no overflowing conversion)
  EXPECT_EQ(src.read(buf, 1, rx_ns), ReadStatus::kTimeout);
  EXPECT_EQ(src.read(buf, 1, rx_ns), ReadStatus::kTimeout);
}

TEST(Endpoint, GivenPortsAndAddresses_WhenParsed_ThenLoopbackIsTheDefaultAndBadOnesAreNamed) {
  EXPECT_EQ(parse_endpoint("9750").host, "127.0.0.1");
  EXPECT_EQ(parse_endpoint("9750").port, 9750);
  EXPECT_EQ(parse_endpoint("0.0.0.0:1234").host, "0.0.0.0");
  EXPECT_EQ(parse_endpoint("localhost:80").port, 80);
  for (const char* bad : {"", "70000", "abc", "1.2.3:80", ":80", "10.0.0.1:x"}) {
    try {
      parse_endpoint(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("\"") + bad), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace armtwin::experiments::twin
