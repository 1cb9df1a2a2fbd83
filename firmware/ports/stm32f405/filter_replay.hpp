// The filters the node program does not run by default, on a recorded sensor stream, for their
// host-vs-target proof: the robust Mahony alone, the paper's Mahony-EKF (paperMahonyEkfParams),
// Madgwick and VQF. The STM32F405 image armtwin_filters (filters_main.cpp) and the host tool
// armtwin_filters_tool (tests/firmware/ports/filters_tool.cpp) both run run_filter_replay() on
// the same bytes, so their output streams must be equal byte for byte. Every filter runs in float
// with its default parameters (the paper's for the Mahony-EKF), set up for the stream's nominal
// period.
// All integers little-endian, floats IEEE-754 binary32.
//
// Input stream:
//   header 12 bytes: "ATFI" | u16 version (2) | u16 0 | f32 nominal period dt [s]
//   per sample, 44 bytes: f32 dt [s] | f32 omega_S[3] [rad/s] | f32 f_S[3] [m/s^2] |
//                         f32 m_S[3] [uT] | u32 flags (bit 0: m_S is a fresh sample)
//   the stream ends after the last whole sample
// Output stream:
//   header 8 bytes: "ATFO" | u16 version (2) | u16 0
//   per sample, 64 bytes: f32 q_WS (w, x, y, z) of Mahony | the paper's Mahony-EKF (after the
//                         EKF) | Madgwick | VQF
//   trailer 12 bytes: "ATEN" | u32 samples run | u32 error (FilterReplayError)
// Instruction stream (target only): per sample u32 of each filter's update(), in that order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/record/record_format.hpp"
#include "firmware/record/replayer.hpp"
#include "fusion/madgwick.hpp"
#include "fusion/mahony.hpp"
#include "fusion/mahony_ekf.hpp"
#include "fusion/vqf.hpp"

namespace armtwin::firmware::filters {

inline constexpr uint8_t kInMagic[4] = {'A', 'T', 'F', 'I'};
inline constexpr uint8_t kOutMagic[4] = {'A', 'T', 'F', 'O'};
inline constexpr uint16_t kVersion = 2;
inline constexpr int kFilters = 4;  // Mahony, the paper's Mahony-EKF, Madgwick, VQF
inline constexpr std::size_t kInHeaderBytes = 12;
inline constexpr std::size_t kInSampleBytes = 44;
inline constexpr std::size_t kOutHeaderBytes = 8;
inline constexpr std::size_t kOutSampleBytes = 16 * kFilters;
inline constexpr std::size_t kOutTrailerBytes = 12;

enum class FilterReplayError : uint32_t {
  kOk = 0,
  kBadHeader = 1,      // not an "ATFI" version-2 stream, or a period that is not positive
  kPartialSample = 2,  // the stream ends inside a sample
};

inline void put_f32(uint8_t* p, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  record::put_u32(p, u);
}
inline float get_f32(const uint8_t* p) {
  const uint32_t u = record::get_u32(p);
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}

// One input sample, in the filters' units.
struct FilterSample {
  float dt_s = 0.0f;
  fusion::Vec3<float> omega_S = fusion::Vec3<float>::Zero();
  fusion::Vec3<float> f_S = fusion::Vec3<float>::Zero();
  fusion::Vec3<float> m_S = fusion::Vec3<float>::Zero();
  bool m_fresh = false;
};

inline void write_input_header(uint8_t* out, float dt_nominal_s) {
  for (int i = 0; i < 4; ++i) out[i] = kInMagic[i];
  record::put_u16(out + 4, kVersion);
  record::put_u16(out + 6, 0);
  put_f32(out + 8, dt_nominal_s);
}

inline void encode_sample(const FilterSample& s, uint8_t* out) {
  put_f32(out, s.dt_s);
  for (int i = 0; i < 3; ++i) {
    put_f32(out + 4 + 4 * i, s.omega_S[i]);
    put_f32(out + 16 + 4 * i, s.f_S[i]);
    put_f32(out + 28 + 4 * i, s.m_S[i]);
  }
  record::put_u32(out + 40, s.m_fresh ? 1u : 0u);
}

inline FilterSample decode_sample(const uint8_t* in) {
  FilterSample s;
  s.dt_s = get_f32(in);
  for (int i = 0; i < 3; ++i) {
    s.omega_S[i] = get_f32(in + 4 + 4 * i);
    s.f_S[i] = get_f32(in + 16 + 4 * i);
    s.m_S[i] = get_f32(in + 28 + 4 * i);
  }
  s.m_fresh = (record::get_u32(in + 40) & 1u) != 0;
  return s;
}

namespace detail {
// Up to n bytes; fewer only at the end of the stream.
inline std::size_t read_up_to(record::ByteSource& in, uint8_t* p, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const std::size_t k = in.read(p + done, n - done);
    if (k == 0) break;
    done += k;
  }
  return done;
}
inline void put_quat(uint8_t* p, const fusion::Quat<float>& q) {
  put_f32(p, q.w);
  put_f32(p + 4, q.x);
  put_f32(p + 8, q.y);
  put_f32(p + 12, q.z);
}
// Out of line, so that the counter reads around a call bracket exactly that filter's update.
template <typename Filter>
[[gnu::noinline]] void update(Filter& f, const FilterSample& s) {
  f.update(s.omega_S, s.f_S, s.m_S, s.dt_s, s.m_fresh);
}
}  // namespace detail

// Runs the four filters over `in` and writes their attitudes to `out`; with `instructions` and
// `counter`, also the counter's difference across each update (the port's instruction count).
inline FilterReplayError run_filter_replay(record::ByteSource& in, record::ByteSink& out,
                                           record::ByteSink* instructions,
                                           record::InstructionCounter counter) {
  uint8_t oh[kOutHeaderBytes] = {
      kOutMagic[0], kOutMagic[1], kOutMagic[2], kOutMagic[3], 0, 0, 0, 0};
  record::put_u16(oh + 4, kVersion);
  out.write(oh, sizeof oh);

  FilterReplayError err = FilterReplayError::kOk;
  uint32_t samples = 0;
  uint8_t h[kInHeaderBytes];
  const bool header_ok = detail::read_up_to(in, h, sizeof h) == sizeof h && h[0] == kInMagic[0] &&
                         h[1] == kInMagic[1] && h[2] == kInMagic[2] && h[3] == kInMagic[3] &&
                         record::get_u16(h + 4) == kVersion && get_f32(h + 8) > 0.0f;
  if (!header_ok) {
    err = FilterReplayError::kBadHeader;
  } else {
    const float dt_nominal_s = get_f32(h + 8);
    fusion::Mahony<float> mahony(fusion::MahonyParams<float>{}, dt_nominal_s);
    fusion::MahonyEkf<float> paper(fusion::paperMahonyEkfParams<float>(), dt_nominal_s);
    fusion::Madgwick<float> madgwick(fusion::MadgwickParams<float>{}, dt_nominal_s);
    fusion::Vqf<float> vqf(fusion::VqfParams<float>{}, dt_nominal_s);
    uint8_t b[kInSampleBytes];
    for (;;) {
      const std::size_t n = detail::read_up_to(in, b, sizeof b);
      if (n == 0) break;
      if (n != sizeof b) {
        err = FilterReplayError::kPartialSample;
        break;
      }
      const FilterSample s = decode_sample(b);
      uint32_t c[kFilters + 1];
      c[0] = counter ? counter() : 0;
      detail::update(mahony, s);
      c[1] = counter ? counter() : 0;
      detail::update(paper, s);
      c[2] = counter ? counter() : 0;
      detail::update(madgwick, s);
      c[3] = counter ? counter() : 0;
      detail::update(vqf, s);
      c[4] = counter ? counter() : 0;
      uint8_t r[kOutSampleBytes];
      detail::put_quat(r, mahony.quat_WS());
      detail::put_quat(r + 16, paper.quatAfter_WS());
      detail::put_quat(r + 32, madgwick.quat_WS());
      detail::put_quat(r + 48, vqf.quat_WS());
      out.write(r, sizeof r);
      if (instructions) {
        uint8_t d[4 * kFilters];
        for (int i = 0; i < kFilters; ++i) record::put_u32(d + 4 * i, c[i + 1] - c[i]);
        instructions->write(d, sizeof d);
      }
      ++samples;
    }
  }
  uint8_t tr[kOutTrailerBytes] = {'A', 'T', 'E', 'N'};
  record::put_u32(tr + 4, samples);
  record::put_u32(tr + 8, static_cast<uint32_t>(err));
  out.write(tr, sizeof tr);
  return err;
}

}  // namespace armtwin::firmware::filters
