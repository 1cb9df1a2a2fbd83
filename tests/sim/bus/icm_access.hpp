// Register access to a virtual ICM-20602 as its driver does it: one SPI transaction per register
// write, per register read and per burst read (address with the read flag, then the bytes out).
#pragma once

#include <cstdint>

#include "sim/bus/virtual_icm20602.hpp"

namespace armtwin::sim::bus::testing {

inline uint8_t rd(SpiDevice& d, uint8_t reg) {
  d.select();
  d.transfer(reg | icm20602_reg::kReadFlag);
  const uint8_t v = d.transfer(0x00);
  d.deselect();
  return v;
}

inline void wr(SpiDevice& d, uint8_t reg, uint8_t v) {
  d.select();
  d.transfer(reg);
  d.transfer(v);
  d.deselect();
}

inline void burst(SpiDevice& d, uint8_t reg, uint8_t* out, int n) {
  d.select();
  d.transfer(reg | icm20602_reg::kReadFlag);
  for (int i = 0; i < n; ++i) out[i] = d.transfer(0x00);
  d.deselect();
}

}  // namespace armtwin::sim::bus::testing
