#include "firmware/link/decoder.hpp"

#include <cstring>

namespace armtwin::firmware::link {

namespace {
int slot(FrameType t) {
  switch (t) {
    case FrameType::kSlaveEuler:
      return 0;
    case FrameType::kSlaveSync:
      return 1;
    case FrameType::kHostJoint:
      return 2;
  }
  return 0;
}

// True if a start pair begins somewhere in buf[1..n).
bool has_start_after_first(const uint8_t* buf, std::size_t n) {
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (buf[i] == kStart1 && buf[i + 1] == kStart2) return true;
  }
  return false;
}
}  // namespace

void Decoder::drop(std::size_t n) {
  if (n >= n_) {
    n_ = 0;
    return;
  }
  std::memmove(buf_, buf_ + n, n_ - n);
  n_ -= n;
}

void Decoder::push(uint8_t byte) {
  buf_[n_++] = byte;  // process() always leaves room for one more byte
  process();
}

void Decoder::check_sequence(const FrameHeader& h) {
  const int s = slot(h.type);
  if (have_seq_[s]) {
    const uint16_t diff = static_cast<uint16_t>(h.seq - last_seq_[s]);
    if (diff == 0 || diff >= 0x8000) {
      ++counters_.out_of_order;
      return;  // keep the newest sequence seen as the reference
    }
    counters_.lost += static_cast<uint32_t>(diff - 1);
  }
  have_seq_[s] = true;
  last_seq_[s] = h.seq;
}

void Decoder::process() {
  for (;;) {
    if (n_ == 0) return;
    if (buf_[0] != kStart1) {
      ++counters_.garbage_bytes;
      drop(1);
      continue;
    }
    if (n_ < 2) return;
    if (buf_[1] != kStart2) {
      ++counters_.garbage_bytes;
      drop(1);
      continue;
    }
    if (n_ < 4) return;
    if (!is_known_type(buf_[2]) || buf_[3] != payload_bytes(static_cast<FrameType>(buf_[2]))) {
      ++counters_.bad_header;
      drop(1);
      continue;
    }
    const std::size_t total = kOverheadBytes + buf_[3];
    if (n_ < total) return;
    const uint16_t crc_rx = static_cast<uint16_t>(buf_[total - 2] | (buf_[total - 1] << 8));
    if (crc16_ccitt(buf_ + 2, total - 4) != crc_rx) {
      if (has_start_after_first(buf_, total)) {
        ++counters_.truncated;
      } else {
        ++counters_.crc_errors;
      }
      drop(1);  // rescan from the next byte: the real frame may start inside this one
      continue;
    }
    DecodedFrame f;
    f.header.type = static_cast<FrameType>(buf_[2]);
    f.header.seq = static_cast<uint16_t>(buf_[4] | (buf_[5] << 8));
    f.header.t_us = static_cast<uint32_t>(buf_[6]) | (static_cast<uint32_t>(buf_[7]) << 8) |
                    (static_cast<uint32_t>(buf_[8]) << 16) | (static_cast<uint32_t>(buf_[9]) << 24);
    f.payload = buf_ + kHeaderBytes;
    f.length = buf_[3];
    ++counters_.frames;
    check_sequence(f.header);
    if (cb_) cb_(f, user_);
    drop(total);
  }
}

void Decoder::finish() {
  // What remains cannot complete. Count the frame it starts as truncated and rescan the rest,
  // which may still hold a complete frame that began inside the cut one.
  while (n_ > 0) {
    if (n_ >= 2) {
      ++counters_.truncated;
    } else {
      ++counters_.garbage_bytes;
    }
    drop(1);
    process();
  }
}

}  // namespace armtwin::firmware::link
