// The filters' replay stream (firmware/ports/stm32f405/filter_replay.hpp) on the host: its output
// against the two filters called directly, its instruction stream, and the errors of a bad stream.
#include "firmware/ports/stm32f405/filter_replay.hpp"
#include "firmware/ports/host/byte_buffers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace armtwin::firmware::filters {
namespace {

using armtwin::firmware::host::VecSink;
using armtwin::firmware::host::VecSource;

constexpr float kDt = 0.005f;

// A level sensor turning about up at 0.4 rad/s, field pointing north and down; the magnetometer
// fresh on every other sample.
std::vector<FilterSample> turning_samples(int n) {
  std::vector<FilterSample> out;
  for (int k = 0; k < n; ++k) {
    const float yaw = 0.4f * kDt * static_cast<float>(k);
    FilterSample s;
    s.dt_s = kDt;
    s.omega_S = fusion::Vec3<float>(0.0f, 0.0f, 0.4f);
    s.f_S = fusion::Vec3<float>(0.0f, 0.0f, 9.80665f);
    // Field (0, 20, -40) uT in W seen from a sensor at heading yaw.
    s.m_S = fusion::Vec3<float>(20.0f * std::sin(yaw), 20.0f * std::cos(yaw), -40.0f);
    s.m_fresh = (k % 2) == 0;
    out.push_back(s);
  }
  return out;
}

std::vector<uint8_t> encode(const std::vector<FilterSample>& samples) {
  std::vector<uint8_t> in(kInHeaderBytes + samples.size() * kInSampleBytes);
  write_input_header(in.data(), kDt);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    encode_sample(samples[k], in.data() + kInHeaderBytes + k * kInSampleBytes);
  }
  return in;
}

uint32_t g_ticks = 0;
uint32_t fake_counter() {
  return g_ticks += 7;
}

// GIVEN an encoded stream of 300 samples, WHEN it is replayed, THEN each output record holds
// exactly the attitudes of a robust Mahony, the paper's Mahony-EKF, a Madgwick and a VQF fed the
// same samples directly, and the trailer counts 300 samples and no error.
TEST(FilterReplay, GivenEncodedSamplesWhenReplayedThenOutputsEqualDirectFilterCalls) {
  const std::vector<FilterSample> samples = turning_samples(300);
  const std::vector<uint8_t> in = encode(samples);
  VecSource src(in);
  VecSink out;
  ASSERT_EQ(run_filter_replay(src, out, nullptr, nullptr), FilterReplayError::kOk);
  ASSERT_EQ(out.v.size(), kOutHeaderBytes + samples.size() * kOutSampleBytes + kOutTrailerBytes);
  EXPECT_EQ(0, std::memcmp(out.v.data(), "ATFO", 4));

  fusion::Mahony<float> mahony(fusion::MahonyParams<float>{}, kDt);
  fusion::MahonyEkf<float> paper(fusion::paperMahonyEkfParams<float>(), kDt);
  fusion::Madgwick<float> madgwick(fusion::MadgwickParams<float>{}, kDt);
  fusion::Vqf<float> vqf(fusion::VqfParams<float>{}, kDt);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const FilterSample& s = samples[k];
    mahony.update(s.omega_S, s.f_S, s.m_S, s.dt_s, s.m_fresh);
    paper.update(s.omega_S, s.f_S, s.m_S, s.dt_s, s.m_fresh);
    madgwick.update(s.omega_S, s.f_S, s.m_S, s.dt_s, s.m_fresh);
    vqf.update(s.omega_S, s.f_S, s.m_S, s.dt_s, s.m_fresh);
    const uint8_t* r = out.v.data() + kOutHeaderBytes + k * kOutSampleBytes;
    const fusion::Quat<float> q[4] = {mahony.quat_WS(), paper.quatAfter_WS(), madgwick.quat_WS(),
                                      vqf.quat_WS()};
    float want[16];
    for (int f = 0; f < 4; ++f) {
      want[4 * f] = q[f].w;
      want[4 * f + 1] = q[f].x;
      want[4 * f + 2] = q[f].y;
      want[4 * f + 3] = q[f].z;
    }
    for (int i = 0; i < 16; ++i) {
      ASSERT_EQ(get_f32(r + 4 * i), want[i]) << "sample " << k << " field " << i;
    }
  }
  const uint8_t* tr = out.v.data() + out.v.size() - kOutTrailerBytes;
  EXPECT_EQ(0, std::memcmp(tr, "ATEN", 4));
  EXPECT_EQ(record::get_u32(tr + 4), 300u);
  EXPECT_EQ(record::get_u32(tr + 8), 0u);
}

// GIVEN a counter that advances by 7 per read, WHEN a stream is replayed with an instruction
// sink, THEN it holds four differences of 7 per sample (one per filter), and the outputs are
// those of a replay without counting.
TEST(FilterReplay, GivenACounterWhenReplayedThenFourCountsPerSampleAndSameOutputs) {
  const std::vector<uint8_t> in = encode(turning_samples(50));
  VecSource src_a(in), src_b(in);
  VecSink out_a, out_b, counts;
  ASSERT_EQ(run_filter_replay(src_a, out_a, nullptr, nullptr), FilterReplayError::kOk);
  ASSERT_EQ(run_filter_replay(src_b, out_b, &counts, &fake_counter), FilterReplayError::kOk);
  EXPECT_EQ(out_a.v, out_b.v);
  ASSERT_EQ(counts.v.size(), 50u * 16u);
  for (std::size_t i = 0; i < counts.v.size(); i += 4) {
    EXPECT_EQ(record::get_u32(counts.v.data() + i), 7u);
  }
}

// GIVEN a stream cut inside its third sample, WHEN replayed, THEN two samples are output and the
// trailer reports kPartialSample.
TEST(FilterReplay, GivenStreamCutInsideASampleWhenReplayedThenPartialSampleReported) {
  std::vector<uint8_t> in = encode(turning_samples(3));
  in.resize(in.size() - 5);
  VecSource src(in);
  VecSink out;
  EXPECT_EQ(run_filter_replay(src, out, nullptr, nullptr), FilterReplayError::kPartialSample);
  ASSERT_EQ(out.v.size(), kOutHeaderBytes + 2 * kOutSampleBytes + kOutTrailerBytes);
  const uint8_t* tr = out.v.data() + out.v.size() - kOutTrailerBytes;
  EXPECT_EQ(record::get_u32(tr + 4), 2u);
  EXPECT_EQ(record::get_u32(tr + 8), static_cast<uint32_t>(FilterReplayError::kPartialSample));
}

// GIVEN a wrong magic, a wrong version, a period of 0 or a stream shorter than the header, WHEN
// replayed, THEN nothing is run and kBadHeader is reported.
TEST(FilterReplay, GivenBadHeaderWhenReplayedThenBadHeaderReported) {
  const std::vector<uint8_t> good = encode(turning_samples(2));
  std::vector<std::vector<uint8_t>> bad(4, good);
  bad[0][0] = 'X';
  bad[1][4] = 3;  // a version this build does not read
  put_f32(bad[2].data() + 8, 0.0f);
  bad[3].resize(kInHeaderBytes - 1);
  for (std::size_t i = 0; i < bad.size(); ++i) {
    VecSource src(bad[i]);
    VecSink out;
    EXPECT_EQ(run_filter_replay(src, out, nullptr, nullptr), FilterReplayError::kBadHeader) << i;
    EXPECT_EQ(out.v.size(), kOutHeaderBytes + kOutTrailerBytes) << i;
  }
}

}  // namespace
}  // namespace armtwin::firmware::filters
