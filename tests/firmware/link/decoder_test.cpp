#include "firmware/link/decoder.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace armtwin::firmware::link {
namespace {

std::vector<uint8_t> euler_frame(uint16_t seq) {
  SlaveEulerPayload p;
  p.rpy_after[0] = static_cast<float>(seq);
  uint8_t buf[kMaxFrameBytes];
  const std::size_t n = encode({FrameType::kSlaveEuler, seq, seq * 2000u}, p, buf);
  return {buf, buf + n};
}

void append(std::vector<uint8_t>& s, const std::vector<uint8_t>& f) {
  s.insert(s.end(), f.begin(), f.end());
}

struct Seqs {
  std::vector<uint16_t> seq;
};
void collect_seq(const DecodedFrame& f, void* user) {
  static_cast<Seqs*>(user)->seq.push_back(f.header.seq);
}

// Frames 0 to 4 back to back, frame 2 changed by `damage`.
template <typename F>
std::vector<uint8_t> five_frames_damaging_frame_2(F damage) {
  std::vector<uint8_t> s;
  for (uint16_t k = 0; k < 5; ++k) {
    auto f = euler_frame(k);
    if (k == 2) damage(f);
    append(s, f);
  }
  return s;
}

struct Decoded {
  std::vector<uint16_t> seq;  // of the frames delivered, in order
  DecoderCounters counters;
};

// The whole stream pushed at once into a fresh decoder, then finished if `finish`.
Decoded decode(const std::vector<uint8_t>& s, bool finish) {
  Seqs got;
  Decoder d(collect_seq, &got);
  d.push(s.data(), s.size());
  if (finish) d.finish();
  return {got.seq, d.counters()};
}

TEST(Decoder, GivenOneFrameWithAFlippedPayloadBitWhenDecodedThenItIsCountedAndTheRestArrive) {
  const Decoded d =
      decode(five_frames_damaging_frame_2([](std::vector<uint8_t>& f) { f[15] ^= 0x10; }), true);
  EXPECT_EQ(d.seq, (std::vector<uint16_t>{0, 1, 3, 4}));
  EXPECT_EQ(d.counters.crc_errors, 1u);
  EXPECT_EQ(d.counters.truncated, 0u);
  EXPECT_EQ(d.counters.lost, 1u);  // the sequence gap 1 -> 3
}

TEST(Decoder, GivenAFrameCutShortWhenTheNextFrameFollowsThenItIsCountedAsTruncated) {
  const Decoded d =
      decode(five_frames_damaging_frame_2([](std::vector<uint8_t>& f) { f.resize(20); }), true);
  EXPECT_EQ(d.seq, (std::vector<uint16_t>{0, 1, 3, 4}));
  EXPECT_EQ(d.counters.truncated, 1u);
  EXPECT_EQ(d.counters.crc_errors, 0u);
  EXPECT_EQ(d.counters.lost, 1u);
}

TEST(Decoder, GivenAStreamEndingMidFrameWhenFinishedThenTheTailIsCountedAsTruncated) {
  std::vector<uint8_t> s = euler_frame(0);
  auto f = euler_frame(1);
  s.insert(s.end(), f.begin(), f.begin() + 30);
  Seqs got;
  Decoder d(collect_seq, &got);
  d.push(s.data(), s.size());
  EXPECT_EQ(got.seq.size(), 1u);
  d.finish();
  EXPECT_EQ(d.counters().truncated, 1u);
  EXPECT_EQ(got.seq.size(), 1u);
}

TEST(Decoder, GivenSwappedAndMissingSequenceNumbersWhenDecodedThenLossAndDisorderAreCounted) {
  std::vector<uint8_t> s;
  for (uint16_t k : {0, 1, 3, 2, 4, 4, 9}) append(s, euler_frame(k));
  const Decoded d = decode(s, false);
  EXPECT_EQ(d.seq.size(), 7u);  // every frame is valid and delivered
  // 1 -> 3 skips one; 3 -> 2 goes back; 2 is ignored as reference, 3 -> 4 fine; 4 -> 4 repeats;
  // 4 -> 9 skips four.
  EXPECT_EQ(d.counters.out_of_order, 2u);
  EXPECT_EQ(d.counters.lost, 1u + 4u);
}

TEST(Decoder, GivenSequenceWrapAroundWhenDecodedThenNothingIsCountedLost) {
  std::vector<uint8_t> s;
  for (uint16_t k : {65534, 65535, 0, 1}) append(s, euler_frame(k));
  const Decoded d = decode(s, false);
  EXPECT_EQ(d.seq.size(), 4u);
  EXPECT_EQ(d.counters.lost, 0u);
  EXPECT_EQ(d.counters.out_of_order, 0u);
}

TEST(Decoder, GivenAMegabyteOfRandomBytesWhenDecodedThenNoFrameIsInventedAndNothingCrashes) {
  std::mt19937_64 rng(20260413);
  std::vector<uint8_t> s(1 << 20);
  for (auto& b : s) b = static_cast<uint8_t>(rng());
  const Decoded d = decode(s, true);
  // A false frame needs a start pair, a valid type/length and a 16-bit CRC match: ~1e-14 per byte.
  EXPECT_EQ(d.seq.size(), 0u);
  EXPECT_GT(d.counters.garbage_bytes, s.size() / 2);
}

TEST(Decoder,
     GivenValidFramesBetweenRandomGarbageAndCutFramesWhenDecodedThenEveryIntactOneArrives) {
  std::mt19937_64 rng(42);
  std::vector<uint8_t> s;
  std::vector<uint16_t> intact;
  int cut = 0;
  for (uint16_t k = 0; k < 2000; ++k) {
    const int gap = static_cast<int>(rng() % 64);
    for (int i = 0; i < gap; ++i) {
      // Garbage rich in start bytes, the hardest case for resynchronisation.
      const uint64_t r = rng();
      s.push_back(r % 4 == 0 ? kStart1 : r % 4 == 1 ? kStart2 : static_cast<uint8_t>(r >> 8));
    }
    auto f = euler_frame(k);
    if (rng() % 10 == 0) {
      f.resize(1 + rng() % (f.size() - 1));
      ++cut;
    } else {
      intact.push_back(k);
    }
    append(s, f);
  }
  Seqs got;
  Decoder d(collect_seq, &got);
  // Feed in uneven chunks.
  std::size_t i = 0;
  while (i < s.size()) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 100, s.size() - i);
    d.push(s.data() + i, n);
    i += n;
  }
  d.finish();
  EXPECT_EQ(got.seq, intact);
  EXPECT_GT(cut, 100);
  EXPECT_GE(d.counters().truncated + d.counters().crc_errors + d.counters().bad_header,
            static_cast<uint32_t>(cut) / 2);
}

}  // namespace
}  // namespace armtwin::firmware::link
