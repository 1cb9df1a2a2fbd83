// The wire formats, defined once for the firmware (both nodes) and the host decoder.
// Every frame (all multi-byte fields little-endian, floats IEEE-754 binary32):
//   offset 0  u8  0xA5            start byte 1
//   offset 1  u8  0x5A            start byte 2
//   offset 2  u8  type            FrameType
//   offset 3  u8  payload length  fixed per type, checked by the decoder
//   offset 4  u16 sequence        per type and sender, +1 per frame, wraps at 65536
//   offset 6  u32 time stamp      sender's time of the data [us], wraps after 71.6 min
//   offset 10 ... payload
//   then      u16 CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor)
//             over bytes 2 .. 10+length-1 (type through payload)
// Payload layouts are in the structs below (docs/firmware.md has byte offsets).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace armtwin::firmware::link {

inline constexpr uint8_t kStart1 = 0xA5;
inline constexpr uint8_t kStart2 = 0x5A;
inline constexpr std::size_t kHeaderBytes = 10;
inline constexpr std::size_t kCrcBytes = 2;
inline constexpr std::size_t kOverheadBytes = kHeaderBytes + kCrcBytes;

enum class FrameType : uint8_t {
  kSlaveEuler = 0x01,  // slave -> master over UART, 500 Hz
  kSlaveSync = 0x02,   // slave -> master over UART, 1 Hz (first one when the slave starts running)
  kHostJoint = 0x10,   // master -> host over the ESP-01S Wi-Fi link, 500 Hz
};

// Status bits carried in the payloads.
inline constexpr uint8_t kFlagMagValid =
    0x01;  // the node's last fusion update used the magnetometer
inline constexpr uint8_t kFlagSlaveFresh = 0x02;  // (host frame) slave angles younger than 10 ms
inline constexpr uint8_t kFlagSlaveMagValid = 0x04;
// The sender's own angles are no estimate (no IMU, not started): the status word says why.
inline constexpr uint8_t kFlagAttitudeInvalid = 0x08;
inline constexpr uint8_t kFlagSlaveAttitudeInvalid = 0x10;  // (host frame) the slave's angles

// Slave Euler angles, z-y-x of q_WS (roll, pitch, yaw) [rad]: after (Mahony-EKF) and before
// (Mahony) correction, and the slave's health (node/health.hpp). 32 bytes.
struct SlaveEulerPayload {
  float rpy_after[3] = {};
  float rpy_before[3] = {};
  uint8_t flags = 0;  // kFlagMagValid, kFlagAttitudeInvalid
  uint8_t reserved = 0;
  uint32_t status = 0;        // the slave's status word (node::HealthBit bits)
  uint16_t fault_events = 0;  // node::fault_events(): its fault counters' sum, saturated
  static constexpr uint8_t kBytes = 32;
};

// Sent once per second: a counter and the slave's tick count at the time stamp. 8 bytes.
struct SlaveSyncPayload {
  uint32_t sync_count = 0;  // 0, 1, 2, ...
  uint32_t tick = 0;        // slave's 1 kHz tick number
  static constexpr uint8_t kBytes = 8;
};

// Master -> host: both segments' orientation, the joint angles two ways, both nodes' health.
// 98 bytes.
struct HostJointPayload {
  float q_WU[4] = {1, 0, 0, 0};  // upper-arm node (master) attitude after the EKF, w x y z
  float q_WF[4] = {1, 0, 0, 0};  // forearm node (slave), rebuilt from its Euler angles
  float rpy_before_U[3] = {};    // before correction [rad]
  float rpy_before_F[3] = {};
  // The paper's joint angles: forearm minus upper-arm Euler angles, yaw wrapped to +-pi [rad].
  float joint_paper[3] = {};  // roll_F - roll_U, pitch_F - pitch_U, yaw_F - yaw_U
  // From the relative rotation q_UF = q_WU^-1 * q_WF = Ry(b) Rz(c) Rx(a), stored a, b, c [rad]:
  // a about the forearm's long axis x (pronation/supination), b about y (the elbow hinge;
  // models/arm.urdf flexion = -b), c about z (carrying angle). See node/joint_angles.hpp.
  float joint_relative[3] = {};
  uint32_t slave_t_us = 0;  // slave time stamp of the angles used (slave clock) [us]
  // kFlagMagValid (master), kFlagSlaveFresh, kFlagSlaveMagValid, kFlagAttitudeInvalid (master),
  // kFlagSlaveAttitudeInvalid
  uint8_t flags = 0;
  uint8_t reserved = 0;
  uint32_t status_U = 0;  // the master's status word (node::HealthBit bits)
  // The slave's, as in its last Euler frame (the master's slave_link_lost says when it is old).
  uint32_t status_F = 0;
  uint16_t fault_events_U = 0;  // node::fault_events() of the master, of the slave
  uint16_t fault_events_F = 0;
  static constexpr uint8_t kBytes = 98;
};

inline constexpr uint8_t payload_bytes(FrameType t) {
  switch (t) {
    case FrameType::kSlaveEuler:
      return SlaveEulerPayload::kBytes;
    case FrameType::kSlaveSync:
      return SlaveSyncPayload::kBytes;
    case FrameType::kHostJoint:
      return HostJointPayload::kBytes;
  }
  return 0;
}
inline constexpr bool is_known_type(uint8_t t) {
  return t == 0x01 || t == 0x02 || t == 0x10;
}
inline constexpr std::size_t frame_bytes(FrameType t) {
  return kOverheadBytes + payload_bytes(t);
}
inline constexpr std::size_t kMaxFrameBytes = kOverheadBytes + HostJointPayload::kBytes;

// CRC-16/CCITT-FALSE; check value of "123456789" is 0x29B1.
uint16_t crc16_ccitt(const uint8_t* data, std::size_t n, uint16_t crc = 0xFFFF);

struct FrameHeader {
  FrameType type = FrameType::kSlaveEuler;
  uint16_t seq = 0;
  uint32_t t_us = 0;
};

// Each encoder writes a complete frame into out (which must hold frame_bytes(type)) and returns
// the number of bytes written.
std::size_t encode(const FrameHeader& h, const SlaveEulerPayload& p, uint8_t* out);
std::size_t encode(const FrameHeader& h, const SlaveSyncPayload& p, uint8_t* out);
std::size_t encode(const FrameHeader& h, const HostJointPayload& p, uint8_t* out);

// Payload parsers for a frame that has passed the decoder's checks (payload points at offset 10).
void parse(const uint8_t* payload, SlaveEulerPayload& p);
void parse(const uint8_t* payload, SlaveSyncPayload& p);
void parse(const uint8_t* payload, HostJointPayload& p);

}  // namespace armtwin::firmware::link
