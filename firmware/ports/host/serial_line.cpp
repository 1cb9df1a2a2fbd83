#include "firmware/ports/host/serial_line.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace armtwin::firmware::host {

int64_t SerialLine::to_bits(int64_t t_ns) const {
  // t_ns * baud fits in int64 for t below ~10^4 s at 921,600 bit/s; use 128 bits to be safe.
  return static_cast<int64_t>(static_cast<__int128>(t_ns) * baud_ / 1000000000);
}

void SerialLine::set_faults(std::vector<LinkFault> faults, const std::vector<uint64_t>& seeds) {
  if (seeds.size() != faults.size())
    throw std::invalid_argument("SerialLine::set_faults: one seed per fault");
  faults_ = std::move(faults);
  fault_rng_.clear();
  for (uint64_t s : seeds) fault_rng_.emplace_back(s);
}

bool SerialLine::arrive(uint8_t& byte) {
  bool keep = true;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const LinkFault& f = faults_[i];
    if (!f.active(now_ns_)) continue;
    sim::sensors::Rng& rng = fault_rng_[i];
    if (rng.uniform() >= f.rate) continue;
    if (f.kind == LinkFault::Kind::kDrop) {
      keep = false;
    } else {
      byte = static_cast<uint8_t>(byte ^ (1u << (rng.next_u64() >> 61)));
      ++corrupted_;
    }
  }
  if (!keep) ++dropped_;
  return keep;
}

void SerialLine::advance(int64_t t_ns) {
  if (t_ns < now_ns_) {
    throw std::invalid_argument("SerialLine::advance: time went backwards to " +
                                std::to_string(t_ns) + " ns");
  }
  now_ns_ = t_ns;
  const int64_t now_bits = to_bits(t_ns);
  while (!tx_.empty()) {
    if (!in_flight_) {
      // The line was idle: this byte starts now (at the last advance before it was queued).
      line_free_bits_ = std::max(line_free_bits_, now_bits) + 10;
      in_flight_ = true;
    }
    if (line_free_bits_ > now_bits) break;
    uint8_t byte = tx_.front();
    tx_.pop_front();
    if (faults_.empty() || arrive(byte)) {
      rx_.push_back(byte);
      ++delivered_;
    }
    in_flight_ = false;
    if (!tx_.empty()) {
      line_free_bits_ += 10;  // back to back
      in_flight_ = true;
    }
  }
}

std::size_t SerialLine::send(const uint8_t* data, std::size_t n) {
  std::size_t k = 0;
  const int64_t now_bits = to_bits(now_ns_);
  for (; k < n && tx_.size() < tx_capacity_; ++k) {
    if (tx_.empty() && !in_flight_) {
      line_free_bits_ = std::max(line_free_bits_, now_bits) + 10;
      in_flight_ = true;
    }
    tx_.push_back(data[k]);
  }
  refused_ += n - k;
  return k;
}

std::size_t SerialLine::receive(uint8_t* data, std::size_t max) {
  std::size_t k = 0;
  for (; k < max && !rx_.empty(); ++k) {
    data[k] = rx_.front();
    rx_.pop_front();
  }
  return k;
}

}  // namespace armtwin::firmware::host
