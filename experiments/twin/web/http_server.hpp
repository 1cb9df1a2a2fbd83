// The live view's HTTP server: httplib's server on a thread of its own, with every connection's
// time to a whole request bounded and their number too (a connection guard, http_server.cpp),
// so a fresh viewer is served under slow and many clients. What it serves (the routes) is the
// view's (web_view.cpp); this file knows nothing of the feed or the page.
#pragma once

#include "experiments/twin/web/web_view.hpp"

#include <httplib.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

namespace armtwin::experiments::twin::web_detail {

// Steady clock [ns]: the guard's and the event streams' time-outs.
int64_t steady_ns();

// "host:port", "[::1]:port" for an IPv6 host.
std::string host_port(const std::string& host, int port);

class ConnectionGuard;

class HttpServer {
 public:
  // Takes host, port, threads, the time-outs and max_connections from params, which must outlive
  // the server.
  explicit HttpServer(const WebViewParams& params);
  ~HttpServer();  // stops the server
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Where the routes go, before start().
  httplib::Server& routes() { return server_; }

  // Binds params.host:params.port and listens on a thread of its own; returns once connections
  // are accepted. Throws std::runtime_error naming host:port if the address cannot be bound.
  void start();
  // Closes the connections waiting for a request, stops accepting, finishes the requests in
  // flight and joins the threads. Idempotent.
  void stop();

  bool started() const { return started_; }       // start() bound the port (stays true after stop())
  bool serving() const { return thread_.joinable(); }  // started and not yet stopped
  bool running() const { return serving() && server_.is_running(); }
  int port() const { return port_; }  // the bound port (the one chosen for params.port = 0)
  WebViewCounters counters() const;

 private:
  const WebViewParams& params_;
  std::unique_ptr<ConnectionGuard> guard_;  // outlives server_: its worker pool refers to it
  httplib::Server server_;
  std::thread thread_;
  std::atomic<bool> listen_returned_{false};
  bool started_ = false;
  int port_ = 0;
};

}  // namespace armtwin::experiments::twin::web_detail
