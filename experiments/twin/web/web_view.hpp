// The twin's live view in a browser: a small HTTP server (cpp-httplib, http_server.hpp) that
// serves one page (index.html and its own scripts, embedded at build time: page_files.hpp), the
// libraries it runs (three.js and Chart.js, read at start from Debian's libjs-three and
// libjs-chart.js), the arm model, a JSON API over a LiveFeed, and an event stream (Server-Sent
// Events) pushing new points and the status. It listens on 127.0.0.1 unless asked otherwise.
// docs/twin.md, "Live view", lists the endpoints.
//
// The server only reads the feed: every request, and every step of an event stream, takes the
// feed's lock once, for a copy of at most kMaxPointsPerResponse points (or the status, or a
// shared_ptr to the PNG), and formats and sends after the lock is released. The receiver's
// publish() therefore waits at most for one bounded copy, however slow or numerous the viewers; a
// viewer that stops reading stalls only the httplib worker thread sending to it, until the write
// time-out frees it. A client that connects and sends its request slowly or not at all is closed
// when request_timeout_ms have passed without a whole request (sooner while others wait for a
// worker), and connections beyond max_connections are answered 503 at once, so a fresh viewer is
// served under slow and many clients. An event stream holds its worker while it lasts, so at most
// max_streams run at once (more are answered 503) and the other workers stay for requests.
#pragma once

#include "experiments/twin/live_feed.hpp"
#include "models/scene.hpp"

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
  // The arm the page draws: the URDF it builds the arm from and how the nodes sit on it (sensor
  // frames in the segment frames, as in the scenario's [truth] mounts). Empty path: no arm drawn.
  std::string arm_urdf_path;
  models::NodeMount upper_arm_mount, forearm_mount;
  // three.js (build/three.min.js, examples/js/controls/OrbitControls.js under three/) and
  // Chart.js (chart.js/chart.min.js) are read from here at start().
  std::string javascript_dir = "/usr/share/javascript";
  int max_streams = 4;         // event streams (/api/events) at once; more get a 503
  int stream_period_ms = 50;   // an event stream pushes new points at most this often [ms]
  int status_period_ms = 500;  // and the status this often [ms]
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

  // Debian's scripts the page loads: URL path under /js/, file under javascript_dir, package.
  struct Script {
    const char* url_name;
    const char* file;
    const char* package;
  };
  static constexpr Script kScripts[] = {
      {"three.min.js", "three/build/three.min.js", "libjs-three"},
      {"OrbitControls.js", "three/examples/js/controls/OrbitControls.js", "libjs-three"},
      {"chart.min.js", "chart.js/chart.min.js", "libjs-chart.js"},
  };

  // The feed must outlive the view.
  WebView(const LiveFeed& feed, WebViewParams params);
  ~WebView();  // stops the server
  WebView(const WebView&) = delete;
  WebView& operator=(const WebView&) = delete;

  // Reads the scripts and the arm model, binds and starts serving on a thread of its own; returns
  // once connections are accepted. Throws std::runtime_error naming the file (and the Debian
  // package that installs it) if a script is missing, models::ModelError for a bad URDF, and
  // std::runtime_error naming host:port if the address cannot be bound.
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
