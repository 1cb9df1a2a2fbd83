#include "firmware/link/frames.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "firmware/link/budget.hpp"
#include "firmware/link/decoder.hpp"

namespace armtwin::firmware::link {
namespace {

struct Collected {
  std::vector<FrameHeader> headers;
  std::vector<std::vector<uint8_t>> payloads;
};
void collect(const DecodedFrame& f, void* user) {
  auto* c = static_cast<Collected*>(user);
  c->headers.push_back(f.header);
  c->payloads.emplace_back(f.payload, f.payload + f.length);
}

bool same_bits(float a, float b) {
  return std::memcmp(&a, &b, 4) == 0;
}

TEST(Crc16, GivenTheStandardCheckStringWhenHashedThenGivesThePublishedCheckValue) {
  const char* s = "123456789";  // CRC-16/CCITT-FALSE check value from the CRC catalogue
  EXPECT_EQ(crc16_ccitt(reinterpret_cast<const uint8_t*>(s), 9), 0x29B1);
}

TEST(Crc16, GivenBuffersAndStartValuesWhenHashedThenMatchesTheBitwiseDefinition) {
  // GIVEN the polynomial's bit-at-a-time definition as a second implementation
  auto bitwise = [](const uint8_t* d, std::size_t n, uint16_t crc) {
    for (std::size_t i = 0; i < n; ++i) {
      crc = static_cast<uint16_t>(crc ^ (d[i] << 8));
      for (int b = 0; b < 8; ++b)
        crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021)
                             : static_cast<uint16_t>(crc << 1);
    }
    return crc;
  };
  uint8_t buf[512];
  for (int i = 0; i < 512; ++i) buf[i] = static_cast<uint8_t>((i * 37 + (i >> 8)) & 0xFF);
  // WHEN every byte value, and runs of mixed bytes from several start values, are hashed
  // THEN both agree
  for (std::size_t n : {0u, 1u, 2u, 7u, 64u, 256u, 512u})
    for (uint16_t start : {uint16_t{0xFFFF}, uint16_t{0x0000}, uint16_t{0x1D0F}})
      EXPECT_EQ(crc16_ccitt(buf, n, start), bitwise(buf, n, start)) << n << " " << start;
  for (int v = 0; v < 256; ++v) {
    const uint8_t b = static_cast<uint8_t>(v);
    EXPECT_EQ(crc16_ccitt(&b, 1), bitwise(&b, 1, 0xFFFF)) << v;
  }
}

TEST(Frames, GivenASyncFrameWhenEncodedThenBytesFollowTheDocumentedLayout) {
  SlaveSyncPayload p;
  p.sync_count = 1;
  p.tick = 0x0102;
  uint8_t buf[kMaxFrameBytes];
  const std::size_t n = encode({FrameType::kSlaveSync, 0x1234, 0x89ABCDEF}, p, buf);
  ASSERT_EQ(n, 20u);
  const uint8_t expected[18] = {0xA5, 0x5A, 0x02, 0x08, 0x34, 0x12, 0xEF, 0xCD, 0xAB,
                                0x89, 0x01, 0x00, 0x00, 0x00, 0x02, 0x01, 0x00, 0x00};
  EXPECT_EQ(std::memcmp(buf, expected, 18), 0);
  const uint16_t crc = crc16_ccitt(buf + 2, 16);
  EXPECT_EQ(buf[18], crc & 0xFF);
  EXPECT_EQ(buf[19], crc >> 8);
}

TEST(Frames, GivenEachFrameTypeWhenEncodedAndDecodedThenEveryFieldRoundTrips) {
  SlaveEulerPayload e;
  for (int i = 0; i < 3; ++i) {
    e.rpy_after[i] = 0.1f * static_cast<float>(i + 1);
    e.rpy_before[i] = -1.5f * static_cast<float>(i + 1);
  }
  e.flags = kFlagMagValid;
  e.status = 0x00812345;
  e.fault_events = 0xBEEF;
  SlaveSyncPayload s{7, 7000};
  HostJointPayload h;
  float v = 0.25f;
  for (float* f : {h.q_WU, h.q_WF}) {
    for (int i = 0; i < 4; ++i) f[i] = (v += 0.125f);
  }
  for (float* f : {h.rpy_before_U, h.rpy_before_F, h.joint_paper, h.joint_relative}) {
    for (int i = 0; i < 3; ++i) f[i] = (v -= 0.375f);
  }
  h.slave_t_us = 123456789;
  h.flags = kFlagSlaveFresh | kFlagMagValid;
  h.status_U = 0x00F00001;
  h.status_F = 0x00000F02;
  h.fault_events_U = 65535;
  h.fault_events_F = 3;

  std::vector<uint8_t> stream;
  uint8_t buf[kMaxFrameBytes];
  stream.insert(stream.end(), buf, buf + encode({FrameType::kSlaveEuler, 65535, 1000}, e, buf));
  stream.insert(stream.end(), buf, buf + encode({FrameType::kSlaveSync, 3, 2000}, s, buf));
  stream.insert(stream.end(), buf, buf + encode({FrameType::kHostJoint, 9, 3000}, h, buf));
  EXPECT_EQ(stream.size(), frame_bytes(FrameType::kSlaveEuler) +
                               frame_bytes(FrameType::kSlaveSync) +
                               frame_bytes(FrameType::kHostJoint));

  Collected c;
  Decoder d(collect, &c);
  d.push(stream.data(), stream.size());
  ASSERT_EQ(c.headers.size(), 3u);
  EXPECT_EQ(d.counters().frames, 3u);
  EXPECT_EQ(d.counters().garbage_bytes + d.counters().crc_errors + d.counters().bad_header, 0u);

  EXPECT_EQ(c.headers[0].type, FrameType::kSlaveEuler);
  EXPECT_EQ(c.headers[0].seq, 65535);
  EXPECT_EQ(c.headers[0].t_us, 1000u);
  SlaveEulerPayload e2;
  parse(c.payloads[0].data(), e2);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(same_bits(e2.rpy_after[i], e.rpy_after[i]));
    EXPECT_TRUE(same_bits(e2.rpy_before[i], e.rpy_before[i]));
  }
  EXPECT_EQ(e2.flags, kFlagMagValid);
  EXPECT_EQ(e2.status, 0x00812345u);
  EXPECT_EQ(e2.fault_events, 0xBEEF);

  SlaveSyncPayload s2;
  parse(c.payloads[1].data(), s2);
  EXPECT_EQ(s2.sync_count, 7u);
  EXPECT_EQ(s2.tick, 7000u);

  HostJointPayload h2;
  parse(c.payloads[2].data(), h2);
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(same_bits(h2.q_WU[i], h.q_WU[i]));
    EXPECT_TRUE(same_bits(h2.q_WF[i], h.q_WF[i]));
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(same_bits(h2.rpy_before_U[i], h.rpy_before_U[i]));
    EXPECT_TRUE(same_bits(h2.rpy_before_F[i], h.rpy_before_F[i]));
    EXPECT_TRUE(same_bits(h2.joint_paper[i], h.joint_paper[i]));
    EXPECT_TRUE(same_bits(h2.joint_relative[i], h.joint_relative[i]));
  }
  EXPECT_EQ(h2.slave_t_us, 123456789u);
  EXPECT_EQ(h2.flags, kFlagSlaveFresh | kFlagMagValid);
  EXPECT_EQ(h2.status_U, 0x00F00001u);
  EXPECT_EQ(h2.status_F, 0x00000F02u);
  EXPECT_EQ(h2.fault_events_U, 65535);
  EXPECT_EQ(h2.fault_events_F, 3);
}

TEST(Frames, GivenTheHealthFieldsWhenEncodedThenTheyLieAtTheDocumentedOffsets) {
  // docs/firmware.md: SlaveEuler payload 26 status u32, 30 fault_events u16; HostJoint payload
  // 86 status_U, 90 status_F (u32), 94 fault_events_U, 96 fault_events_F (u16), little-endian.
  SlaveEulerPayload e;
  e.status = 0x04030201;
  e.fault_events = 0x0605;
  HostJointPayload h;
  h.status_U = 0x14131211;
  h.status_F = 0x24232221;
  h.fault_events_U = 0x3231;
  h.fault_events_F = 0x4241;
  uint8_t buf[kMaxFrameBytes];
  ASSERT_EQ(encode({FrameType::kSlaveEuler, 0, 0}, e, buf), 44u);
  const uint8_t* pe = buf + kHeaderBytes;
  EXPECT_EQ(pe[26], 0x01);
  EXPECT_EQ(pe[29], 0x04);
  EXPECT_EQ(pe[30], 0x05);
  EXPECT_EQ(pe[31], 0x06);
  ASSERT_EQ(encode({FrameType::kHostJoint, 0, 0}, h, buf), 110u);
  const uint8_t* ph = buf + kHeaderBytes;
  EXPECT_EQ(ph[86], 0x11);
  EXPECT_EQ(ph[89], 0x14);
  EXPECT_EQ(ph[90], 0x21);
  EXPECT_EQ(ph[93], 0x24);
  EXPECT_EQ(ph[94], 0x31);
  EXPECT_EQ(ph[95], 0x32);
  EXPECT_EQ(ph[96], 0x41);
  EXPECT_EQ(ph[97], 0x42);
}

TEST(LinkBudget, GivenTheFrameRatesWhenSentAt500kbitThenTheSlaveUartKeepsItsMargin) {
  // By hand: Euler frame 12 + 32 = 44 bytes, 440 bit times, 500 per second = 220,000 bit/s;
  // sync frame 12 + 8 = 20 bytes once a second = 200 bit/s.
  EXPECT_EQ(frame_bytes(FrameType::kSlaveEuler), 44u);
  EXPECT_EQ(frame_bytes(FrameType::kSlaveSync), 20u);
  EXPECT_EQ(kSlaveUartBitsPerSecond, 220200u);
  EXPECT_LT(kSlaveUartBitsPerSecond, 500000u);
  // Host frame: 12 + 98 = 110 bytes at 500 Hz = 550,000 bit/s on the ESP-01S UART.
  EXPECT_EQ(frame_bytes(FrameType::kHostJoint), 110u);
  EXPECT_EQ(kHostUartBitsPerSecond, 550000u);
  EXPECT_LT(kHostUartBitsPerSecond, kHostUartBaud);
  std::printf("slave UART: %u of %u bit/s (%.1f %% load, margin %.1f %%)\n",
              kSlaveUartBitsPerSecond, kSlaveUartBaud, kSlaveUartLoadPermille / 10.0,
              100.0 - kSlaveUartLoadPermille / 10.0);
  std::printf("host UART:  %u of %u bit/s (%.1f %% load, margin %.1f %%)\n", kHostUartBitsPerSecond,
              kHostUartBaud, kHostUartLoadPermille / 10.0, 100.0 - kHostUartLoadPermille / 10.0);
}

}  // namespace
}  // namespace armtwin::firmware::link
