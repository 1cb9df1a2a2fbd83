// Streaming frame decoder for any mix of frame types. Bytes go in one at a time or in blocks;
// complete frames with a valid header and CRC come out through a callback. After garbage or a
// damaged frame it resynchronises on the next start pair. Fixed storage, never allocates, never
// reads out of bounds whatever the input.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/link/frames.hpp"

namespace armtwin::firmware::link {

struct DecodedFrame {
  FrameHeader header;
  const uint8_t* payload = nullptr;  // valid only during the callback
  uint8_t length = 0;
};

struct DecoderCounters {
  uint32_t frames = 0;         // delivered (valid CRC)
  uint32_t garbage_bytes = 0;  // bytes skipped while hunting for a start pair
  uint32_t bad_header = 0;     // start pair followed by an unknown type or wrong length
  uint32_t crc_errors = 0;     // complete frame whose CRC does not match (corrupted)
  uint32_t truncated = 0;      // frame cut short: the next start pair came before its end
  uint32_t lost = 0;           // frames missing according to the sequence numbers
  uint32_t out_of_order = 0;   // sequence number went backwards or repeated
};

class Decoder {
 public:
  using Callback = void (*)(const DecodedFrame& frame, void* user);

  Decoder(Callback cb, void* user) : cb_(cb), user_(user) {}

  void push(uint8_t byte);
  void push(const uint8_t* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) push(data[i]);
  }
  // End of stream: an incomplete frame still buffered counts as truncated.
  void finish();

  const DecoderCounters& counters() const { return counters_; }

 private:
  void process();
  void drop(std::size_t n);
  void check_sequence(const FrameHeader& h);

  Callback cb_;
  void* user_;
  uint8_t buf_[kMaxFrameBytes] = {};
  std::size_t n_ = 0;
  // Last sequence number per frame type (index by a small slot map).
  bool have_seq_[3] = {false, false, false};
  uint16_t last_seq_[3] = {0, 0, 0};
  DecoderCounters counters_;
};

}  // namespace armtwin::firmware::link
