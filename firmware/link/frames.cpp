#include "firmware/link/frames.hpp"

#include <type_traits>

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

// Reads what Writer writes, through the same calls (each fills its argument).
struct Reader {
  const uint8_t* p;
  void u8(uint8_t& v) { v = *p++; }
  void u16(uint16_t& v) {
    uint8_t lo, hi;
    u8(lo);
    u8(hi);
    v = static_cast<uint16_t>(lo | (static_cast<uint16_t>(hi) << 8));
  }
  void u32(uint32_t& v) {
    uint16_t lo, hi;
    u16(lo);
    u16(hi);
    v = lo | (static_cast<uint32_t>(hi) << 16);
  }
  void f32(float& v) {
    uint32_t u;
    u32(u);
    std::memcpy(&v, &u, 4);
  }
  void f32s(float* v, int n) {
    for (int i = 0; i < n; ++i) f32(v[i]);
  }
};

// Each payload's fields in wire order, once for both directions: Io is the Writer (P a const
// payload) or the Reader (P the payload it fills).
template <typename P, typename Payload>
using IfPayload = std::enable_if_t<std::is_same_v<std::remove_const_t<P>, Payload>>;

template <typename Io, typename P>
IfPayload<P, SlaveEulerPayload> payload_fields(Io& io, P& p) {
  io.f32s(p.rpy_after, 3);
  io.f32s(p.rpy_before, 3);
  io.u8(p.flags);
  io.u8(p.reserved);
  io.u32(p.status);
  io.u16(p.fault_events);
}

template <typename Io, typename P>
IfPayload<P, SlaveSyncPayload> payload_fields(Io& io, P& p) {
  io.u32(p.sync_count);
  io.u32(p.tick);
}

template <typename Io, typename P>
IfPayload<P, HostJointPayload> payload_fields(Io& io, P& p) {
  io.f32s(p.q_WU, 4);
  io.f32s(p.q_WF, 4);
  io.f32s(p.rpy_before_U, 3);
  io.f32s(p.rpy_before_F, 3);
  io.f32s(p.joint_paper, 3);
  io.f32s(p.joint_relative, 3);
  io.u32(p.slave_t_us);
  io.u8(p.flags);
  io.u8(p.reserved);
  io.u32(p.status_U);
  io.u32(p.status_F);
  io.u16(p.fault_events_U);
  io.u16(p.fault_events_F);
}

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

// The frame of type `type` around payload p: header (h0 with that type), payload, CRC.
template <typename P>
std::size_t encode_frame(const FrameHeader& h0, FrameType type, const P& p, uint8_t* out) {
  FrameHeader h = h0;
  h.type = type;
  Writer w{begin_frame(h, out)};
  payload_fields(w, p);
  return end_frame(out, w.p);
}

template <typename P>
void parse_payload(const uint8_t* payload, P& p) {
  Reader r{payload};
  payload_fields(r, p);
}

}  // namespace

std::size_t encode(const FrameHeader& h, const SlaveEulerPayload& p, uint8_t* out) {
  return encode_frame(h, FrameType::kSlaveEuler, p, out);
}

std::size_t encode(const FrameHeader& h, const SlaveSyncPayload& p, uint8_t* out) {
  return encode_frame(h, FrameType::kSlaveSync, p, out);
}

std::size_t encode(const FrameHeader& h, const HostJointPayload& p, uint8_t* out) {
  return encode_frame(h, FrameType::kHostJoint, p, out);
}

void parse(const uint8_t* payload, SlaveEulerPayload& p) {
  parse_payload(payload, p);
}

void parse(const uint8_t* payload, SlaveSyncPayload& p) {
  parse_payload(payload, p);
}

void parse(const uint8_t* payload, HostJointPayload& p) {
  parse_payload(payload, p);
}

}  // namespace armtwin::firmware::link
