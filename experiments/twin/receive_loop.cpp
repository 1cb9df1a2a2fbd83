#include "experiments/twin/receive_loop.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace armtwin::experiments::twin {

const char* describe(ReceiveEnd why) {
  switch (why) {
    case ReceiveEnd::kStopped:
      return "interrupted";
    case ReceiveEnd::kSourceEnded:
      return "source ended";
    case ReceiveEnd::kDuration:
      return "duration reached";
    case ReceiveEnd::kIdle:
      return "idle timeout";
  }
  return "?";
}

std::unique_ptr<ByteSource> open_source(const SourceChoice& c) {
  if (!c.udp.empty() + !c.tcp.empty() + !c.serial.empty() + !c.replay.empty() > 1)
    throw std::invalid_argument("choose one source of udp, tcp, serial, replay");
  if (!c.tcp.empty()) return std::make_unique<TcpSource>(parse_endpoint(c.tcp), c.tcp_once, c.tcp_params);
  if (!c.serial.empty()) return std::make_unique<SerialSource>(c.serial, c.baud);
  if (!c.replay.empty()) return std::make_unique<FileSource>(c.replay, c.speed, c.baud);
  return std::make_unique<UdpSource>(parse_endpoint(c.udp.empty() ? kDefaultUdp : c.udp));
}

void publish_kernel_drops(const ByteSource& source, LiveFeed& feed) {
  if (const auto* udp = dynamic_cast<const UdpSource*>(&source))
    feed.set_kernel_drops(udp->kernel_drops());
}

ReceiveEnd receive(ByteSource& source, Session& session, const ReceiveParams& params,
                   const ReceiveHooks& hooks) {
  const auto ns = [](double s) { return static_cast<int64_t>(s * 1e9); };
  const int64_t feed_every_ns = ns(params.feed_every_s);
  const int64_t progress_every_ns = ns(params.progress_every_s);
  SessionClock clock;
  std::vector<uint8_t> buf;
  // last_data_ns: the last read that gave bytes; armed_ns: when the idle timeout began to count.
  int64_t last_data_ns = -1, armed_ns = -1, last_progress_ns = 0, last_feed_ns = 0;
  while (!(hooks.stop && *hooks.stop)) {
    int64_t rx_ns = 0;
    const ReadStatus st = source.read(buf, params.read_timeout_ms, rx_ns);
    if (st == ReadStatus::kEnd) return ReceiveEnd::kSourceEnded;
    const int64_t now = clock.now_ns();
    if (st == ReadStatus::kData) {
      session.on_bytes(buf.data(), buf.size(), rx_ns);
      last_data_ns = now;
    }
    if (armed_ns < 0 && (hooks.idle_armed ? hooks.idle_armed->load() : last_data_ns >= 0))
      armed_ns = now;
    if (hooks.feed && now - last_feed_ns > feed_every_ns) {
      last_feed_ns = now;
      hooks.feed->set_counters(session.counters());
      publish_kernel_drops(source, *hooks.feed);
    }
    if (params.duration_s > 0 && now > ns(params.duration_s)) return ReceiveEnd::kDuration;
    if (params.idle_timeout_s > 0 && armed_ns >= 0 &&
        now - std::max(last_data_ns, armed_ns) > ns(params.idle_timeout_s))
      return ReceiveEnd::kIdle;
    if (hooks.on_progress && now - last_progress_ns > progress_every_ns) {
      last_progress_ns = now;
      hooks.on_progress(session.counters());
    }
  }
  return ReceiveEnd::kStopped;
}

}  // namespace armtwin::experiments::twin
