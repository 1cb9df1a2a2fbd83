// Link budgets, checked at compile time: every UART byte costs 10 bit times (start, 8 data, stop).
#pragma once

#include <cstdint>

#include "firmware/link/frames.hpp"

namespace armtwin::firmware::link {

inline constexpr uint32_t kBitsPerUartByte = 10;

// Slave -> master UART (the paper: 500,000 bit/s).
inline constexpr uint32_t kSlaveUartBaud = 500000;
inline constexpr uint32_t kSlaveEulerRateHz = 500;
inline constexpr uint32_t kSlaveSyncRateHz = 1;
// Master -> ESP-01S UART feeding the Wi-Fi link. The paper gives no rate; 921,600 bit/s is an
// ESP8266 AT-firmware setting that carries the 500 Hz host stream.
inline constexpr uint32_t kHostUartBaud = 921600;
inline constexpr uint32_t kHostRateHz = 500;

inline constexpr uint32_t kSlaveUartBitsPerSecond =
    static_cast<uint32_t>(frame_bytes(FrameType::kSlaveEuler)) * kBitsPerUartByte *
        kSlaveEulerRateHz +
    static_cast<uint32_t>(frame_bytes(FrameType::kSlaveSync)) * kBitsPerUartByte * kSlaveSyncRateHz;
inline constexpr uint32_t kHostUartBitsPerSecond =
    static_cast<uint32_t>(frame_bytes(FrameType::kHostJoint)) * kBitsPerUartByte * kHostRateHz;

// The worst 2 ms window must also fit: one Euler frame plus a sync frame within one Euler period.
inline constexpr uint32_t kSlaveWorstPeriodBits =
    static_cast<uint32_t>(frame_bytes(FrameType::kSlaveEuler) +
                          frame_bytes(FrameType::kSlaveSync)) *
    kBitsPerUartByte;
inline constexpr uint32_t kSlaveBitsPerEulerPeriod = kSlaveUartBaud / kSlaveEulerRateHz;

static_assert(kSlaveUartBitsPerSecond < kSlaveUartBaud, "slave frames exceed 500,000 bit/s");
static_assert(kSlaveWorstPeriodBits < kSlaveBitsPerEulerPeriod,
              "an Euler frame plus a sync frame do not fit one Euler period");
static_assert(kHostUartBitsPerSecond < kHostUartBaud, "host frames exceed the ESP-01S UART rate");

// Load in per mille, for the docs and the test that prints the margin.
inline constexpr uint32_t kSlaveUartLoadPermille =
    static_cast<uint32_t>(uint64_t{kSlaveUartBitsPerSecond} * 1000 / kSlaveUartBaud);
inline constexpr uint32_t kHostUartLoadPermille =
    static_cast<uint32_t>(uint64_t{kHostUartBitsPerSecond} * 1000 / kHostUartBaud);

}  // namespace armtwin::firmware::link
