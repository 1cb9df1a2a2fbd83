// A simulated UART line: bytes queued by the sender arrive at the receiver after their 10 bit
// times (start, 8 data, stop) at the line's baud rate, one after the other. The transmit FIFO has a
// fixed capacity, like the firmware's ring buffer; bytes beyond it are refused (counted). Faults
// on the line (a loose wire, noise) drop or corrupt bytes as they arrive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "firmware/hal/hal.hpp"
#include "sim/sensors/random.hpp"

namespace armtwin::firmware::host {

// A fault on the line over [start_ns, stop_ns) of true time: each byte that arrives in it is
// lost (kDrop) or has one bit flipped (kCorrupt, the bit drawn uniformly) with probability rate.
struct LinkFault {
  enum class Kind : uint8_t { kDrop = 0, kCorrupt = 1 };
  Kind kind = Kind::kDrop;
  int64_t start_ns = 0;
  int64_t stop_ns = std::numeric_limits<int64_t>::max();
  double rate = 1.0;
  bool active(int64_t t_ns) const { return t_ns >= start_ns && t_ns < stop_ns; }
};

class SerialLine {
 public:
  explicit SerialLine(uint32_t baud, std::size_t tx_capacity = 256)
      : baud_(baud), tx_capacity_(tx_capacity) {}

  // Simulated time [ns]; must not go backwards. Delivers every byte whose stop bit has ended.
  void advance(int64_t t_ns);

  // Sender side (time = the last advance()).
  std::size_t send(const uint8_t* data, std::size_t n);
  // Receiver side: bytes delivered so far.
  std::size_t receive(uint8_t* data, std::size_t max);
  std::size_t available() const { return rx_.size(); }

  uint32_t baud() const { return baud_; }
  uint64_t bytes_delivered() const { return delivered_; }
  uint64_t bytes_refused() const { return refused_; }
  std::size_t tx_queued() const { return tx_.size(); }

  // A power-off at one end: the sender's queued bytes (and the one on the wire) are lost, or the
  // bytes the receiver had not yet read.
  void clear_queued() {
    tx_.clear();
    in_flight_ = false;
  }
  void clear_received() { rx_.clear(); }

  // Faults on the line; seeds[i] seeds fault i's draws (one stream each).
  void set_faults(std::vector<LinkFault> faults, const std::vector<uint64_t>& seeds);
  uint64_t bytes_dropped() const { return dropped_; }      // lost by a kDrop fault
  uint64_t bytes_corrupted() const { return corrupted_; }  // a bit flipped by a kCorrupt fault

 private:
  // Time in bit periods: t_bits = t_ns * baud / 1e9 (exact integer arithmetic).
  int64_t to_bits(int64_t t_ns) const;
  // The faults' effect on one arriving byte: false = lost.
  bool arrive(uint8_t& byte);

  uint32_t baud_;
  std::size_t tx_capacity_;
  std::deque<uint8_t> tx_;
  std::deque<uint8_t> rx_;
  int64_t now_ns_ = 0;
  int64_t line_free_bits_ = 0;  // bit time at which the byte in flight (tx_.front()) ends
  bool in_flight_ = false;
  uint64_t delivered_ = 0;
  uint64_t refused_ = 0;
  std::vector<LinkFault> faults_;
  std::vector<sim::sensors::Rng> fault_rng_;
  uint64_t dropped_ = 0, corrupted_ = 0;
};

// The HAL view of one end of a pair of lines.
class SerialPort final : public hal::Uart {
 public:
  SerialPort(SerialLine* tx, SerialLine* rx) : tx_(tx), rx_(rx) {}
  std::size_t send(const uint8_t* data, std::size_t n) override {
    return tx_ ? tx_->send(data, n) : 0;
  }
  std::size_t receive(uint8_t* data, std::size_t max) override {
    return rx_ ? rx_->receive(data, max) : 0;
  }

 private:
  SerialLine* tx_;
  SerialLine* rx_;
};

}  // namespace armtwin::firmware::host
