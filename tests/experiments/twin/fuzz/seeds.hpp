// The fuzzer's seed inputs (layout in ingest_fuzz_check.hpp): valid frames of all three types as
// the firmware sends them, in several chunkings, and a stream with one of every kind of damage.
// make_seeds.cpp writes them to corpus/; the regression test checks the committed files still
// match.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "firmware/link/frames.hpp"

namespace armtwin::experiments::twin::fuzz {

namespace seeds {

namespace link = firmware::link;
using Bytes = std::vector<uint8_t>;

inline link::HostJointPayload host_payload() {
  link::HostJointPayload p;
  p.q_WF[0] = 0.6f;
  p.q_WF[2] = 0.8f;
  p.rpy_before_F[1] = 1.75f;
  p.joint_paper[1] = 1.75f;
  p.joint_relative[1] = 1.75f;
  p.flags = link::kFlagMagValid | link::kFlagSlaveFresh;
  return p;
}

template <class Payload>
Bytes frame(link::FrameType type, uint16_t seq, uint32_t t_us, const Payload& p) {
  uint8_t buf[link::kMaxFrameBytes];
  const std::size_t n = link::encode({type, seq, t_us}, p, buf);
  return {buf, buf + n};
}
inline Bytes host(uint16_t seq, uint32_t t_us, link::HostJointPayload p = host_payload()) {
  p.slave_t_us = t_us / 2;
  return frame(link::FrameType::kHostJoint, seq, t_us, p);
}
inline Bytes euler(uint16_t seq, uint32_t t_us) {
  link::SlaveEulerPayload p;
  p.rpy_after[0] = 0.25f;
  p.rpy_before[2] = -0.5f;
  return frame(link::FrameType::kSlaveEuler, seq, t_us, p);
}
inline Bytes sync(uint32_t count, uint32_t t_us) {
  link::SlaveSyncPayload p;
  p.sync_count = count;
  p.tick = t_us / 1000;
  return frame(link::FrameType::kSlaveSync, static_cast<uint16_t>(count), t_us, p);
}

inline void add(Bytes& s, const Bytes& b) {
  s.insert(s.end(), b.begin(), b.end());
}
inline Bytes cut(Bytes b, std::size_t n) {
  b.resize(n);
  return b;
}
inline Bytes zero_crc(Bytes b) {
  b[b.size() - 1] = 0;
  b[b.size() - 2] = 0;
  return b;
}
inline Bytes with_control(uint8_t control, const Bytes& chunks, const Bytes& stream) {
  Bytes in{control};
  add(in, chunks);
  add(in, stream);
  return in;
}

// A clean stream: the slave's sync and Euler frames and the master's host frames, interleaved.
inline Bytes clean_stream(int host_frames) {
  Bytes s;
  add(s, sync(0, 1000));
  for (int k = 0; k < host_frames; ++k) {
    add(s, euler(static_cast<uint16_t>(k), 2000u + 2000u * k));
    add(s, host(static_cast<uint16_t>(k), 2500u + 2000u * k));
  }
  return s;
}

// One of every kind of damage; the counts it must give are worked out in the regression test.
inline Bytes damaged_stream() {
  Bytes s = {0x00, 0x11, 0x22};      // 3 garbage bytes
  add(s, host(0, 4294965000u));      // accepted 1
  add(s, {0xA5, 0x5A, 0x33, 0x00});  // bad header, then 3 garbage bytes
  add(s, host(1, 4294967000u));      // accepted 2, +2000 us
  add(s, host(2, 1704u));            // accepted 3, +2000 us across the 32-bit wrap
  Bytes bad = euler(0, 1800u);
  bad[15] ^= 0x10;
  add(s, bad);                      // CRC error, then 43 garbage bytes
  add(s, euler(1, 2000u));          // other type
  add(s, euler(3, 6000u));          // other type, 1 lost
  add(s, euler(3, 6000u));          // other type, out of order
  add(s, cut(host(3, 3704u), 30));  // truncated, then 29 garbage bytes
  add(s, host(3, 3704u));           // accepted 4, +2000 us
  link::HostJointPayload nan_q = host_payload();
  nan_q.q_WU[1] = std::numeric_limits<float>::quiet_NaN();
  add(s, host(4, 5704u, nan_q));  // rejected 1
  link::HostJointPayload big = host_payload();
  big.joint_paper[0] = 7.0f;
  add(s, host(5, 7704u, big));       // rejected 2
  add(s, host(6, 13704u));           // accepted 5, +10000 us: a gap
  add(s, host(7, 11704u));           // accepted 6, -2000 us: time backwards
  add(s, sync(1, 12000u));           // other type
  add(s, cut(host(8, 15704u), 50));  // truncated at finish(), then 49 garbage bytes
  add(s, {0xA5});                    // a lone start byte: garbage at finish()
  return s;
}

// Frames whose CRC the harness repairs (control bit 3): impossible contents behind valid CRCs.
inline Bytes hostile_stream() {
  Bytes s;
  link::HostJointPayload p = host_payload();
  p.q_WU[0] = std::numeric_limits<float>::quiet_NaN();
  add(s, zero_crc(host(0, 2000u, p)));
  p = host_payload();
  p.rpy_before_U[2] = -std::numeric_limits<float>::infinity();
  add(s, zero_crc(host(1, 4000u, p)));
  p = host_payload();
  p.q_WF[0] = 1.06f;  // norm just beyond the 0.05 tolerance
  add(s, zero_crc(host(2, 6000u, p)));
  add(s, zero_crc(host(3, 8000u)));
  add(s, zero_crc(euler(0, 8000u)));
  add(s, zero_crc(sync(0, 9000u)));
  return s;
}

}  // namespace seeds

// (file name, contents) of every seed.
inline std::vector<std::pair<std::string, std::vector<uint8_t>>> make_seeds() {
  using namespace seeds;
  return {
      {"seed-clean-one-push", with_control(0x00, {}, clean_stream(4))},
      {"seed-clean-byte-by-byte", with_control(0x01, {1}, clean_stream(2))},
      {"seed-clean-odd-chunks", with_control(0x03, {7, 0, 61}, clean_stream(3))},
      {"seed-damaged", with_control(0x02, {13, 40}, damaged_stream())},
      {"seed-hostile-repaired", with_control(0x08, {}, hostile_stream())},
  };
}

}  // namespace armtwin::experiments::twin::fuzz
