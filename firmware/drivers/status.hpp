// Driver results. A chip that is missing or answers with the wrong identity is an error the node
// reports (node/health.hpp); it is never silently used.
#pragma once

#include <cstdint>

namespace armtwin::firmware::drivers {

// A wait counted on the node's own oscillator, lengthened by margin_permille / 1000 (rounded
// up) so that a clock running fast by up to that much still waits at least `us` of true time.
inline constexpr uint32_t with_clock_margin(uint32_t us, uint32_t margin_permille) {
  return us + static_cast<uint32_t>((static_cast<uint64_t>(us) * margin_permille + 999u) / 1000u);
}

enum class Status : uint8_t {
  kOk = 0,
  kNoDevice = 1,        // no answer: I2C NACK, or an SPI bus that reads all 0x00 / 0xFF
  kWrongId = 2,         // WHO_AM_I / WIA is not the expected value
  kConfigMismatch = 3,  // a configuration register did not read back as written
  kBusError = 4,        // a transaction failed after init
  kNotInitialised = 5,
  kInProgress = 6,  // a stepped init is still running (Icm20602::step_init, Ak8975 restart)
};

inline const char* to_string(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kNoDevice:
      return "no device";
    case Status::kWrongId:
      return "wrong id";
    case Status::kConfigMismatch:
      return "config mismatch";
    case Status::kBusError:
      return "bus error";
    case Status::kNotInitialised:
      return "not initialised";
    case Status::kInProgress:
      return "in progress";
  }
  return "?";
}

}  // namespace armtwin::firmware::drivers
