// The invariants the twin's receiver must keep whatever bytes arrive, as one function shared by the
// libFuzzer target (clang, sanitizers) and the corpus replay in the normal test suite (g++).
//
// Input layout (what the fuzzer mutates):
//   byte 0        control: bits 0-2 = m, the number of chunk-length bytes; bit 3 = repair CRCs
//   bytes 1..m    chunk lengths, used in turn (0 is an empty push); m = 0: one push of everything
//   the rest      the byte stream
// With "repair CRCs" every complete frame candidate (start pair, known type, its length) gets a
// correct CRC before it is pushed, so hostile contents reach the ingest's plausibility checks
// instead of dying at the CRC.
//
// The oracle is a second decoder written differently: it scans the whole stream at once, from each
// position deciding garbage / bad header / CRC error / truncated / frame and how many bytes that
// decision needs. The streaming decoder must make the same decisions in the same order, each as
// soon as its bytes have been pushed (or at finish()), whatever the chunking; the ingest counters,
// samples, indexes, receive times and unwrapped time stamps follow from those decisions.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "experiments/twin/ingest.hpp"
#include "firmware/link/decoder.hpp"
#include "firmware/link/frames.hpp"

namespace armtwin::experiments::twin::fuzz {

namespace link = firmware::link;

struct FuzzInput {
  std::vector<std::size_t> chunks;  // push sizes, used in turn; empty: one push
  bool repair_crc = false;
  std::vector<uint8_t> stream;
};

inline constexpr uint8_t kControlRepairCrc = 0x08;

inline FuzzInput split_input(const uint8_t* data, std::size_t size) {
  FuzzInput in;
  if (size == 0) return in;
  const std::size_t m = std::min<std::size_t>(data[0] & 0x07, size - 1);
  in.repair_crc = (data[0] & kControlRepairCrc) != 0;
  std::size_t sum = 0;
  for (std::size_t i = 0; i < m; ++i) {
    in.chunks.push_back(data[1 + i]);
    sum += data[1 + i];
  }
  if (sum == 0) in.chunks.clear();  // only empty pushes would never end
  in.stream.assign(data + 1 + m, data + size);
  return in;
}

inline uint16_t le16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
inline uint32_t le32(const uint8_t* p) {
  return le16(p) | (static_cast<uint32_t>(le16(p + 2)) << 16);
}

// Length of the frame a candidate at s[i] announces, or 0 if s[i] does not start a valid header.
inline std::size_t announced_bytes(const std::vector<uint8_t>& s, std::size_t i) {
  if (i + 4 > s.size() || s[i] != link::kStart1 || s[i + 1] != link::kStart2) return 0;
  if (!link::is_known_type(s[i + 2])) return 0;
  if (s[i + 3] != link::payload_bytes(static_cast<link::FrameType>(s[i + 2]))) return 0;
  return link::kOverheadBytes + s[i + 3];
}

// Writes a correct CRC into every complete candidate, left to right, skipping over each one.
inline void repair_crcs(std::vector<uint8_t>& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const std::size_t total = announced_bytes(s, i);
    if (total == 0 || i + total > s.size()) {
      ++i;
      continue;
    }
    const uint16_t crc = link::crc16_ccitt(s.data() + i + 2, total - 4);
    s[i + total - 2] = static_cast<uint8_t>(crc);
    s[i + total - 1] = static_cast<uint8_t>(crc >> 8);
    i += total;
  }
}

// One decision of the reference scan.
enum class Kind { kGarbage, kBadHeader, kCrcError, kTruncated, kFrame };
inline constexpr std::size_t kAtFinish = std::numeric_limits<std::size_t>::max();
struct Decision {
  Kind kind = Kind::kGarbage;
  std::size_t begin = 0;     // stream offset it is about
  std::size_t consumed = 1;  // bytes it removes
  std::size_t ready = 0;     // bytes pushed before the streaming decoder can make it, or kAtFinish
};

// The reference scan over the whole stream. Each decision needs some bytes; the streaming decoder
// decides in order, so a decision is ready when it and every earlier one have their bytes.
inline std::vector<Decision> reference_scan(const std::vector<uint8_t>& s) {
  std::vector<Decision> out;
  std::size_t ready = 0;
  auto decide = [&](Kind k, std::size_t i, std::size_t consumed, std::size_t need) {
    ready = std::max(ready, need);
    out.push_back({k, i, consumed, ready});
  };
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const std::size_t rem = n - i;
    if (s[i] != link::kStart1) {
      decide(Kind::kGarbage, i, 1, i + 1);
    } else if (rem < 2) {
      decide(Kind::kGarbage, i, 1, kAtFinish);  // a lone first start byte at the end
    } else if (s[i + 1] != link::kStart2) {
      decide(Kind::kGarbage, i, 1, i + 2);
    } else if (rem < 4) {
      decide(Kind::kTruncated, i, 1, kAtFinish);
    } else if (announced_bytes(s, i) == 0) {
      decide(Kind::kBadHeader, i, 1, i + 4);
    } else if (const std::size_t total = announced_bytes(s, i); rem < total) {
      decide(Kind::kTruncated, i, 1, kAtFinish);
    } else if (link::crc16_ccitt(s.data() + i + 2, total - 4) != le16(s.data() + i + total - 2)) {
      // A start pair inside the failed frame means it was cut short by the next one.
      bool start_inside = false;
      for (std::size_t j = i + 1; j + 1 < i + total; ++j)
        start_inside = start_inside || (s[j] == link::kStart1 && s[j + 1] == link::kStart2);
      decide(start_inside ? Kind::kTruncated : Kind::kCrcError, i, 1, i + total);
    } else {
      decide(Kind::kFrame, i, total, i + total);
      i += total;
      continue;
    }
    ++i;
  }
  return out;
}

// What the ingest must have produced after a prefix of the decisions.
class Model {
 public:
  explicit Model(const IngestParams& params) : params_(params) {}

  // Applies one decision about stream s; rx_ns is the receive time of the push that made it ready.
  // Returns "" or what the frame round trip got wrong.
  std::string apply(const Decision& d, const std::vector<uint8_t>& s, int64_t rx_ns) {
    link::DecoderCounters& l = c_.link;
    switch (d.kind) {
      case Kind::kGarbage:
        ++l.garbage_bytes;
        return {};
      case Kind::kBadHeader:
        ++l.bad_header;
        return {};
      case Kind::kCrcError:
        ++l.crc_errors;
        return {};
      case Kind::kTruncated:
        ++l.truncated;
        return {};
      case Kind::kFrame:
        break;
    }
    const uint8_t* f = s.data() + d.begin;
    link::FrameHeader h;
    h.type = static_cast<link::FrameType>(f[2]);
    h.seq = le16(f + 4);
    h.t_us = le32(f + 6);
    ++l.frames;
    sequence(h);
    const std::string rt = round_trip(h, f, d.consumed);
    if (!rt.empty()) return rt;
    if (h.type != link::FrameType::kHostJoint) {
      ++c_.other_types;
      return {};
    }
    TwinSample x;
    link::parse(f + link::kHeaderBytes, x.frame);
    if (!Ingest::plausible(x.frame, params_.max_quat_norm_error)) {
      ++c_.rejected;
      return {};
    }
    if (have_time_) {
      const int32_t step = static_cast<int32_t>(h.t_us - last_t_us_);
      if (step <= 0) ++c_.time_backwards;
      if (step > 0 && step > c_.longest_gap_us) c_.longest_gap_us = step;
      if (step > 0 && step > params_.gap_factor * params_.frame_period_s * 1e6) ++c_.gaps;
      t_us_ += step;
    } else {
      t_us_ = h.t_us;
      have_time_ = true;
    }
    last_t_us_ = h.t_us;
    x.index = c_.accepted++;
    x.rx_ns = rx_ns;
    x.seq = h.seq;
    x.t_device_us = t_us_;
    samples_.push_back(x);
    frame_begin_.push_back(d.begin);
    return {};
  }

  const IngestCounters& counters() const { return c_; }
  const std::vector<TwinSample>& samples() const { return samples_; }
  const std::vector<std::size_t>& frame_begin() const { return frame_begin_; }

 private:
  void sequence(const link::FrameHeader& h) {
    const int k = h.type == link::FrameType::kSlaveEuler  ? 0
                  : h.type == link::FrameType::kSlaveSync ? 1
                                                          : 2;
    if (have_seq_[k]) {
      const uint16_t diff = static_cast<uint16_t>(h.seq - seq_[k]);
      if (diff == 0 || diff >= 0x8000) {
        ++c_.link.out_of_order;
        return;
      }
      c_.link.lost += diff - 1u;
    }
    have_seq_[k] = true;
    seq_[k] = h.seq;
  }

  // encode(parse(frame)) must give the frame's bytes back, for every type.
  static std::string round_trip(const link::FrameHeader& h, const uint8_t* f, std::size_t total) {
    uint8_t out[link::kMaxFrameBytes] = {};
    std::size_t n = 0;
    const uint8_t* payload = f + link::kHeaderBytes;
    switch (h.type) {
      case link::FrameType::kSlaveEuler: {
        link::SlaveEulerPayload p;
        link::parse(payload, p);
        n = link::encode(h, p, out);
        break;
      }
      case link::FrameType::kSlaveSync: {
        link::SlaveSyncPayload p;
        link::parse(payload, p);
        n = link::encode(h, p, out);
        break;
      }
      case link::FrameType::kHostJoint: {
        link::HostJointPayload p;
        link::parse(payload, p);
        n = link::encode(h, p, out);
        break;
      }
    }
    if (n != total || std::memcmp(out, f, total) != 0)
      return "encode(parse(frame)) differs from the frame's bytes";
    return {};
  }

  IngestParams params_;
  IngestCounters c_;
  std::vector<TwinSample> samples_;
  std::vector<std::size_t> frame_begin_;  // stream offset of each sample's frame
  bool have_seq_[3] = {false, false, false};
  uint16_t seq_[3] = {0, 0, 0};
  bool have_time_ = false;
  uint32_t last_t_us_ = 0;
  int64_t t_us_ = 0;
};

// The counters the reference model expects after the whole stream and finish().
inline IngestCounters expected_counters(const std::vector<uint8_t>& s,
                                        const IngestParams& params = {}) {
  Model m(params);
  for (const Decision& d : reference_scan(s)) m.apply(d, s, 0);
  IngestCounters c = m.counters();
  c.bytes = s.size();
  return c;
}

inline std::string diff_counters(const IngestCounters& got, const IngestCounters& want) {
  std::string out;
  auto cmp = [&](const char* name, uint64_t g, uint64_t w) {
    if (g != w)
      out +=
          std::string(" ") + name + "=" + std::to_string(g) + " (want " + std::to_string(w) + ")";
  };
  cmp("frames", got.link.frames, want.link.frames);
  cmp("garbage_bytes", got.link.garbage_bytes, want.link.garbage_bytes);
  cmp("bad_header", got.link.bad_header, want.link.bad_header);
  cmp("crc_errors", got.link.crc_errors, want.link.crc_errors);
  cmp("truncated", got.link.truncated, want.link.truncated);
  cmp("lost", got.link.lost, want.link.lost);
  cmp("out_of_order", got.link.out_of_order, want.link.out_of_order);
  cmp("bytes", got.bytes, want.bytes);
  cmp("accepted", got.accepted, want.accepted);
  cmp("rejected", got.rejected, want.rejected);
  cmp("other_types", got.other_types, want.other_types);
  cmp("gaps", got.gaps, want.gaps);
  cmp("longest_gap_us", static_cast<uint64_t>(got.longest_gap_us),
      static_cast<uint64_t>(want.longest_gap_us));
  cmp("time_backwards", got.time_backwards, want.time_backwards);
  return out;
}

// A frame the firmware could have sent: after any input and finish(), it must decode.
inline std::vector<uint8_t> known_host_frame(uint16_t seq, uint32_t t_us) {
  link::HostJointPayload p;
  p.q_WF[0] = 0.6f;
  p.q_WF[3] = 0.8f;
  p.joint_paper[1] = -1.25f;
  p.slave_t_us = t_us - 3000u;
  p.flags = link::kFlagMagValid | link::kFlagSlaveFresh;
  uint8_t buf[link::kMaxFrameBytes];
  const std::size_t n = link::encode({link::FrameType::kHostJoint, seq, t_us}, p, buf);
  return {buf, buf + n};
}

// Runs one fuzz input through an Ingest and checks every invariant. Returns "" if all hold, else a
// description of the first one broken.
inline std::string check_ingest(const uint8_t* data, std::size_t size) {
  FuzzInput in = split_input(data, size);
  if (in.repair_crc) repair_crcs(in.stream);
  const std::vector<uint8_t>& s = in.stream;
  const IngestParams params;

  std::string error;
  auto fail = [&](const std::string& what) {
    if (error.empty()) error = what;
  };
  std::vector<TwinSample> got;
  std::vector<uint8_t> sink_bytes(link::kMaxFrameBytes);
  Ingest* ingest_ptr = nullptr;
  Ingest ingest(
      [&](const TwinSample& x) {
        // Inside the sink: the counters already include this sample.
        if (!Ingest::plausible(x.frame, params.max_quat_norm_error))
          fail("a delivered sample fails Ingest::plausible");
        if (x.index != got.size())
          fail("sample index " + std::to_string(x.index) + ", want " + std::to_string(got.size()));
        if (ingest_ptr->counters().accepted != got.size() + 1)
          fail("accepted counter does not match the samples delivered");
        if (!got.empty()) {
          // One 32-bit step read as signed: -2^31 (a stamp exactly half the clock away counts as
          // backwards) up to 2^31 - 1.
          const int64_t step = x.t_device_us - got.back().t_device_us;
          if (step < -(int64_t{1} << 31) || step >= (int64_t{1} << 31))
            fail("unwrapped device time steps outside [-2^31, 2^31) us");
        }
        got.push_back(x);
      },
      params);
  ingest_ptr = &ingest;

  // The streaming run, checked against the reference after every push.
  const std::vector<Decision> decisions = reference_scan(s);
  {
    std::size_t consumed = 0;
    for (const Decision& d : decisions) consumed += d.consumed;
    if (consumed != s.size()) return "reference scan does not account for every byte";
  }
  Model model(params);
  std::size_t next = 0;  // first decision not yet applied to the model
  std::size_t pushed = 0;
  int64_t rx_ns = 0;
  std::size_t chunk = 0;
  std::size_t checked = 0;  // samples already compared with the reference
  auto compare = [&](const char* when) {
    IngestCounters want = model.counters();
    want.bytes = pushed;
    const IngestCounters c = ingest.counters();
    const std::string diff = diff_counters(c, want);
    if (!diff.empty()) fail(std::string(when) + ": counters differ from the reference:" + diff);
    if (c.accepted + c.rejected + c.other_types != c.link.frames)
      fail(std::string(when) + ": accepted + rejected + other_types != link frames");
    if (c.bytes != pushed) fail(std::string(when) + ": bytes counter != bytes pushed");
    if (c.link.garbage_bytes > c.bytes) fail(std::string(when) + ": more garbage than bytes");
    if (got.size() != model.samples().size()) {
      fail(std::string(when) + ": " + std::to_string(got.size()) + " samples, want " +
           std::to_string(model.samples().size()));
      return;
    }
    for (std::size_t k = checked; k < got.size(); ++k) {
      const TwinSample& g = got[k];
      const TwinSample& w = model.samples()[k];
      uint8_t enc[link::kMaxFrameBytes];
      link::encode({link::FrameType::kHostJoint, g.seq, static_cast<uint32_t>(g.t_device_us)},
                   g.frame, enc);
      const uint8_t* frame = s.data() + model.frame_begin()[k];
      if (g.index != w.index || g.seq != w.seq || g.rx_ns != w.rx_ns ||
          g.t_device_us != w.t_device_us)
        fail(std::string(when) + ": sample " + std::to_string(k) + " differs from the reference");
      else if (std::memcmp(enc, frame, link::frame_bytes(link::FrameType::kHostJoint)) != 0)
        fail(std::string(when) + ": sample " + std::to_string(k) + " is not its frame's contents");
    }
    checked = got.size();
  };
  do {
    const std::size_t n = in.chunks.empty()
                              ? s.size()
                              : std::min(in.chunks[chunk % in.chunks.size()], s.size() - pushed);
    ++chunk;
    rx_ns += 1000;
    ingest.push(s.data() + pushed, n, rx_ns);
    pushed += n;
    while (next < decisions.size() && decisions[next].ready <= pushed) {
      const std::string e = model.apply(decisions[next++], s, rx_ns);
      if (!e.empty()) fail(e);
    }
    compare("after a push");
    if (!error.empty()) return error;
  } while (pushed < s.size());

  ingest.finish();
  while (next < decisions.size()) {
    const std::string e = model.apply(decisions[next++], s, rx_ns);
    if (!e.empty()) fail(e);
  }
  compare("after finish()");
  if (!error.empty()) return error;

  // Nothing may stay buffered: a valid frame pushed now decodes at once, and a second finish()
  // changes nothing.
  const IngestCounters before = ingest.counters();
  const uint16_t seq = static_cast<uint16_t>(got.empty() ? 7 : got.back().seq + 1);
  const uint32_t t_us = static_cast<uint32_t>(got.empty() ? 1000 : got.back().t_device_us + 2000);
  const std::vector<uint8_t> known = known_host_frame(seq, t_us);
  ingest.push(known.data(), known.size(), rx_ns + 1000);
  IngestCounters after = ingest.counters();
  if (after.link.frames != before.link.frames + 1 || after.accepted != before.accepted + 1)
    return "a valid frame pushed after finish() was not decoded: the decoder kept bytes";
  if (after.link.garbage_bytes != before.link.garbage_bytes ||
      after.link.bad_header != before.link.bad_header ||
      after.link.crc_errors != before.link.crc_errors ||
      after.link.truncated != before.link.truncated || after.bytes != before.bytes + known.size())
    return "a valid frame pushed after finish() changed the error counters";
  link::HostJointPayload want;
  link::parse(known.data() + link::kHeaderBytes, want);
  if (got.size() != before.accepted + 1 || got.back().seq != seq ||
      got.back().rx_ns != rx_ns + 1000 ||
      std::memcmp(got.back().frame.q_WF, want.q_WF, sizeof want.q_WF) != 0 ||
      got.back().frame.slave_t_us != want.slave_t_us)
    return "the valid frame pushed after finish() arrived wrong";
  ingest.finish();
  if (!diff_counters(ingest.counters(), after).empty())
    return "finish() with nothing buffered changed the counters";
  return error;
}

}  // namespace armtwin::experiments::twin::fuzz
