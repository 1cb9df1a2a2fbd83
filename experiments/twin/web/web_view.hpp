// The twin's live view in a browser: a small HTTP server (cpp-httplib) that serves one page
// (index.html, embedded at build time) and a JSON API over a LiveFeed. It listens on 127.0.0.1
// unless asked otherwise. docs/twin.md, "Live view", lists the endpoints.
//
// The server only reads the feed: every request takes the feed's lock once, for a copy of at most
// kMaxPointsPerResponse points (or the status, or a shared_ptr to the PNG), and formats and sends
// the response after the lock is released. The receiver's publish() therefore waits at most for
// one bounded copy, however slow or numerous the viewers; a viewer that stops reading stalls only
// the httplib worker thread sending to it, until the write time-out frees it. A client that
// connects and sends its request slowly or not at all is closed when request_timeout_ms have
// passed without a whole request (sooner while others wait for a worker), and connections beyond
// max_connections are answered 503 at once, so a fresh viewer is served under slow and many
// clients.
#pragma once

#include "experiments/twin/live_feed.hpp"

#include <cstddef>
#include <memory>
#include <string>

namespace armtwin::experiments::twin {

struct WebViewParams {
  std::string host = "127.0.0.1";  // listen address; another one only when asked
  int port = 9760;                 // TCP port (0: any free port, see WebView::port())
  std::string title = "armtwin live";  // shown in the page's title and heading
  int threads = 8;                 // worker threads serving requests [-]
  int write_timeout_s = 5;         // a viewer that stops reading is dropped after this [s]
  int max_connections = 32;        // connections held at once (waiting or served); more get a 503
  // A request must have arrived whole this long after its connection was accepted, or after the
  // previous answer on it (keep-alive), or the connection is closed: a client sending its
  // header slowly (a slow-loris) holds a worker no longer than this [ms].
  int request_timeout_ms = 2000;
  // The same while connections wait for a worker, counted from when a worker took the connection
  // or answered on it: under load, idle and slow connections give way to the waiting ones [ms].
  int busy_request_timeout_ms = 250;
};

struct WebViewCounters {
  uint64_t accepted = 0;   // connections seen
  uint64_t refused = 0;    // answered 503 and closed: max_connections were held
  uint64_t timed_out = 0;  // closed because no whole request came in time
};

class WebView {
 public:
  // Points in one /api/points response at most; a larger max= is clamped to it.
  static constexpr std::size_t kMaxPointsPerResponse = 5000;

  // The feed must outlive the view.
  WebView(const LiveFeed& feed, WebViewParams params);
  ~WebView();  // stops the server
  WebView(const WebView&) = delete;
  WebView& operator=(const WebView&) = delete;

  // Binds and starts serving on a thread of its own; returns once connections are accepted.
  // Throws std::runtime_error naming host:port if the address cannot be bound.
  void start();
  // Stops accepting, finishes the requests in flight and joins the threads. Idempotent.
  void stop();

  bool running() const;
  WebViewCounters counters() const;
  int port() const;         // the bound port once started (the one chosen when params.port = 0)
  std::string url() const;  // "http://127.0.0.1:9760/"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace armtwin::experiments::twin
