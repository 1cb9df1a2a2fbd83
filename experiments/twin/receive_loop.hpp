// The receiver's loop: reads a byte source into a session until the source ends, a stop is
// asked for, or a time limit is reached. The live feed's counters (and a UDP socket's kernel
// drops) are handed over on a timer of their own, so they stay current when the stream stops.
#pragma once

#include "experiments/twin/byte_source.hpp"
#include "experiments/twin/ingest.hpp"
#include "experiments/twin/live_feed.hpp"
#include "experiments/twin/session.hpp"
#include "firmware/link/budget.hpp"

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace armtwin::experiments::twin {

enum class ReceiveEnd { kStopped, kSourceEnded, kDuration, kIdle };
// "interrupted", "source ended", "duration reached", "idle timeout".
const char* describe(ReceiveEnd why);

struct ReceiveParams {
  int read_timeout_ms = 100;      // the longest one read waits, so the checks below run [ms]
  double duration_s = 0.0;        // end this long after the loop started [s]; 0: no limit
  double idle_timeout_s = 0.0;    // end once no bytes came for this long [s]; 0: never
  double feed_every_s = 0.25;     // the feed's counters and kernel drops at this interval [s]
  double progress_every_s = 1.0;  // on_progress at this interval [s]
};

struct ReceiveHooks {
  const std::atomic<bool>* stop = nullptr;  // ends the loop once set (a signal, another thread)
  // The idle timeout counts once this is set, from the later of then and the last bytes. Null:
  // it counts from the last bytes, once the first bytes came.
  const std::atomic<bool>* idle_armed = nullptr;
  LiveFeed* feed = nullptr;  // may be null
  std::function<void(const IngestCounters&)> on_progress;  // may be empty
};

// Reads `source` into `session` until one of the ends above; does not finish the session.
ReceiveEnd receive(ByteSource& source, Session& session, const ReceiveParams& params,
                   const ReceiveHooks& hooks = {});

// Where the bytes come from: at most one of udp, tcp, serial and replay; none of them is UDP on
// kDefaultUdp.
inline constexpr const char* kDefaultUdp = "9750";
struct SourceChoice {
  std::string udp, tcp, serial, replay;  // [HOST:]PORT, [HOST:]PORT, a tty, a file
  uint32_t baud = firmware::link::kHostUartBaud;  // the serial line's rate; a plain capture is timed at it [bit/s]
  double speed = 1.0;        // replay pace: multiple of real time; 0: as fast as possible
  bool tcp_once = false;     // TcpSource's once
  TcpParams tcp_params;
};
// Opens the chosen source; throws std::invalid_argument if more than one is chosen, and what the
// source's constructor throws (naming the address, device or file).
std::unique_ptr<ByteSource> open_source(const SourceChoice& choice);

// Hands a UDP source's kernel drops to the feed (nothing for other sources).
void publish_kernel_drops(const ByteSource& source, LiveFeed& feed);

}  // namespace armtwin::experiments::twin
