// Driver results. A chip that is missing or answers with the wrong identity is an error the node
// reports (and stops on); it is never silently used.
#pragma once

#include <cstdint>

namespace armtwin::firmware::drivers {

enum class Status : uint8_t {
  kOk = 0,
  kNoDevice = 1,        // no answer: I2C NACK, or an SPI bus that reads all 0x00 / 0xFF
  kWrongId = 2,         // WHO_AM_I / WIA is not the expected value
  kConfigMismatch = 3,  // a configuration register did not read back as written
  kBusError = 4,        // a transaction failed after init
  kNotInitialised = 5,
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
  }
  return "?";
}

}  // namespace armtwin::firmware::drivers
