#include "firmware/record/replayer.hpp"

#include <cstring>

#include "firmware/record/record_format.hpp"
#include "firmware/record/replay_hal.hpp"

namespace armtwin::firmware::record {

namespace {

bool read_exact(ByteSource& in, uint8_t* p, std::size_t n) {
  while (n > 0) {
    const std::size_t k = in.read(p, n);
    if (k == 0) return false;
    p += k;
    n -= k;
  }
  return true;
}

void put_f32(uint8_t* p, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  put_u32(p, u);
}

// One block: kind, tick and the bytes (into block).
bool read_block(ByteSource& in, uint8_t& kind, uint32_t& tick, Block& block) {
  uint8_t h[kBlockHeaderBytes];
  if (!read_exact(in, h, sizeof h)) return false;
  kind = h[0];
  tick = get_u32(h + 1);
  const std::size_t n = get_u16(h + 5);
  if (n > kMaxBlockBytes) return false;
  block.clear();
  block.n = n;
  return read_exact(in, block.bytes, n);
}

}  // namespace

ReplayError run_replay(ByteSource& in, ByteSink& out, ByteSink* instructions,
                       const node::NodeParams& params, InstructionCounter counter) {
  Block block;
  ReplaySpi spi(block);
  ReplayI2c i2c(block);
  TickClock clock;
  node::NodeCore core(spi, i2c, clock, params);

  uint8_t fh[kFileHeaderBytes];
  uint32_t ticks = 0;
  ReplayError err = ReplayError::kOk;
  uint8_t kind = 0;
  uint32_t tick = 0;
  uint8_t oh[kOutputHeaderBytes] = {'A', 'T', 'O', 'U', 1, 0, 0, 0};

  if (!read_exact(in, fh, sizeof fh) || !check_file_header(fh)) {
    err = ReplayError::kBadHeader;
  } else if (!read_block(in, kind, tick, block) || kind != kKindInit) {
    err = ReplayError::kBadBlock;
  } else {
    clock.set(0);
    core.power_up();
    if (!block.fully_consumed()) err = ReplayError::kMismatch;
  }
  oh[6] = static_cast<uint8_t>(core.imu_status());
  oh[7] = static_cast<uint8_t>(core.mag_status());
  out.write(oh, sizeof oh);

  bool ended = false;
  while (err == ReplayError::kOk) {
    if (!read_block(in, kind, tick, block)) {
      err = ReplayError::kBadBlock;
      break;
    }
    if (kind == kKindEnd) {
      ended = true;
      break;
    }
    if (kind != kKindTick) {
      err = ReplayError::kBadBlock;
      break;
    }
    const uint64_t t_us = static_cast<uint64_t>(tick) * params.tick_us;
    clock.set(t_us);
    core.sample(tick, t_us);
    const bool running = core.phase() == node::NodePhase::kRunning;
    const uint32_t c0 = counter ? counter() : 0;
    core.update();
    const uint32_t c1 = counter ? counter() : 0;
    if (!block.fully_consumed()) {
      err = ReplayError::kMismatch;
      break;
    }
    ++ticks;
    const node::NodeOutput& o = core.output();
    if (running && o.updated) {
      uint8_t r[kOutputTickBytes];
      put_u32(r, o.tick);
      for (int i = 0; i < 3; ++i) {
        put_f32(r + 4 + 4 * i, o.rpy_before[i]);
        put_f32(r + 16 + 4 * i, o.rpy_after[i]);
      }
      for (int i = 0; i < 4; ++i) put_f32(r + 28 + 4 * i, o.q_before_WS[i]);
      out.write(r, sizeof r);
      if (instructions) {
        uint8_t c[4];
        put_u32(c, c1 - c0);
        instructions->write(c, 4);
      }
    }
  }
  if (err == ReplayError::kOk && !ended) err = ReplayError::kNoEnd;
  uint8_t tr[kOutputTrailerBytes] = {'A', 'T', 'E', 'N'};
  put_u32(tr + 4, ticks);
  put_u32(tr + 8, static_cast<uint32_t>(err));
  out.write(tr, sizeof tr);
  return err;
}

}  // namespace armtwin::firmware::record
