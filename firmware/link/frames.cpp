#include "firmware/link/frames.hpp"

namespace armtwin::firmware::link {

namespace {

// The CRC of each byte value, a byte at a time (512 bytes of flash): the bitwise loop of the
// polynomial 0x1021 run at compile time.
struct Crc16Table {
  uint16_t v[256];
  constexpr Crc16Table() : v{} {
    for (int i = 0; i < 256; ++i) {
      uint16_t crc = static_cast<uint16_t>(i << 8);
      for (int b = 0; b < 8; ++b)
        crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021)
                             : static_cast<uint16_t>(crc << 1);
      v[i] = crc;
    }
  }
};
constexpr Crc16Table kCrc16Table;

}  // namespace

uint16_t crc16_ccitt(const uint8_t* data, std::size_t n, uint16_t crc) {
  for (std::size_t i = 0; i < n; ++i)
    crc = static_cast<uint16_t>((crc << 8) ^ kCrc16Table.v[(crc >> 8) ^ data[i]]);
  return crc;
}

namespace {

// Little-endian writer/reader independent of the host's byte order.
struct Writer {
  uint8_t* p;
  void u8(uint8_t v) { *p++ = v; }
  void u16(uint16_t v) {
    u8(static_cast<uint8_t>(v));
    u8(static_cast<uint8_t>(v >> 8));
  }
  void u32(uint32_t v) {
    u16(static_cast<uint16_t>(v));
    u16(static_cast<uint16_t>(v >> 16));
  }
  void f32(float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    u32(u);
  }
  void f32s(const float* v, int n) {
    for (int i = 0; i < n; ++i) f32(v[i]);
  }
};

struct Reader {
  const uint8_t* p;
  uint8_t u8() { return *p++; }
  uint16_t u16() {
    const uint16_t lo = u8();
    return static_cast<uint16_t>(lo | (static_cast<uint16_t>(u8()) << 8));
  }
  uint32_t u32() {
    const uint32_t lo = u16();
    return lo | (static_cast<uint32_t>(u16()) << 16);
  }
  float f32() {
    const uint32_t u = u32();
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  }
  void f32s(float* v, int n) {
    for (int i = 0; i < n; ++i) v[i] = f32();
  }
};

uint8_t* begin_frame(const FrameHeader& h, uint8_t* out) {
  Writer w{out};
  w.u8(kStart1);
  w.u8(kStart2);
  w.u8(static_cast<uint8_t>(h.type));
  w.u8(payload_bytes(h.type));
  w.u16(h.seq);
  w.u32(h.t_us);
  return w.p;
}

std::size_t end_frame(uint8_t* out, uint8_t* end) {
  const uint16_t crc = crc16_ccitt(out + 2, static_cast<std::size_t>(end - out - 2));
  Writer w{end};
  w.u16(crc);
  return static_cast<std::size_t>(w.p - out);
}

}  // namespace

std::size_t encode(const FrameHeader& h0, const SlaveEulerPayload& p, uint8_t* out) {
  FrameHeader h = h0;
  h.type = FrameType::kSlaveEuler;
  Writer w{begin_frame(h, out)};
  w.f32s(p.rpy_after, 3);
  w.f32s(p.rpy_before, 3);
  w.u8(p.flags);
  w.u8(p.reserved);
  w.u32(p.status);
  w.u16(p.fault_events);
  return end_frame(out, w.p);
}

std::size_t encode(const FrameHeader& h0, const SlaveSyncPayload& p, uint8_t* out) {
  FrameHeader h = h0;
  h.type = FrameType::kSlaveSync;
  Writer w{begin_frame(h, out)};
  w.u32(p.sync_count);
  w.u32(p.tick);
  return end_frame(out, w.p);
}

std::size_t encode(const FrameHeader& h0, const HostJointPayload& p, uint8_t* out) {
  FrameHeader h = h0;
  h.type = FrameType::kHostJoint;
  Writer w{begin_frame(h, out)};
  w.f32s(p.q_WU, 4);
  w.f32s(p.q_WF, 4);
  w.f32s(p.rpy_before_U, 3);
  w.f32s(p.rpy_before_F, 3);
  w.f32s(p.joint_paper, 3);
  w.f32s(p.joint_relative, 3);
  w.u32(p.slave_t_us);
  w.u8(p.flags);
  w.u8(p.reserved);
  w.u32(p.status_U);
  w.u32(p.status_F);
  w.u16(p.fault_events_U);
  w.u16(p.fault_events_F);
  return end_frame(out, w.p);
}

void parse(const uint8_t* payload, SlaveEulerPayload& p) {
  Reader r{payload};
  r.f32s(p.rpy_after, 3);
  r.f32s(p.rpy_before, 3);
  p.flags = r.u8();
  p.reserved = r.u8();
  p.status = r.u32();
  p.fault_events = r.u16();
}

void parse(const uint8_t* payload, SlaveSyncPayload& p) {
  Reader r{payload};
  p.sync_count = r.u32();
  p.tick = r.u32();
}

void parse(const uint8_t* payload, HostJointPayload& p) {
  Reader r{payload};
  r.f32s(p.q_WU, 4);
  r.f32s(p.q_WF, 4);
  r.f32s(p.rpy_before_U, 3);
  r.f32s(p.rpy_before_F, 3);
  r.f32s(p.joint_paper, 3);
  r.f32s(p.joint_relative, 3);
  p.slave_t_us = r.u32();
  p.flags = r.u8();
  p.reserved = r.u8();
  p.status_U = r.u32();
  p.status_F = r.u32();
  p.fault_events_U = r.u16();
  p.fault_events_F = r.u16();
}

}  // namespace armtwin::firmware::link
