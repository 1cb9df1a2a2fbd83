#include "experiments/twin/web/http_server.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <list>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

namespace armtwin::experiments::twin::web_detail {

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string host_port(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

// Keeps every connection's time to a whole request bounded, and their number. httplib 0.11
// reads a request on a worker with a time-out per read only, so a header sent a line at a time
// holds the worker for ever; and it hands the accepted socket only to a private function. So
// the guard finds each new connection's socket itself, when the listening thread queues it (the
// one socket on the server's port it has not seen), keeps a duplicate of it (the socket then
// lives, and its descriptor number means it, until the guard lets go), and a watchdog thread
// shuts down the sockets of connections whose request is late: the worker's read returns and
// it closes the connection.
class ConnectionGuard {
 public:
  enum class Phase { kQueued, kReading, kHandling };
  struct Conn {
    int watch_fd = -1;
    uint64_t inode = 0;
    Phase phase = Phase::kQueued;
    int64_t request_since_ns = 0;  // accepted, or the previous answer sent
    int64_t worker_since_ns = 0;   // a worker took it, or the previous answer sent
    bool cut = false;
  };
  using ConnPtr = std::shared_ptr<Conn>;

  explicit ConnectionGuard(const WebViewParams& p) : params_(p) {}
  ~ConnectionGuard() { stop_watchdog(); }

  void set_port(int port) { port_ = port; }
  void start_watchdog() { watchdog_ = std::thread([this] { watch(); }); }
  void stop_watchdog() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      quit_ = true;
    }
    cv_.notify_all();
    if (watchdog_.joinable()) watchdog_.join();
  }
  // From now on every connection not being answered is closed at once (the server is stopping).
  void close_all_waiting() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stopping_ = true;
    }
    cv_.notify_all();
  }

  // On the listening thread, right after an accept: the new connection (null if not found),
  // and whether it is one too many.
  ConnPtr admit(bool& refuse) {
    std::lock_guard<std::mutex> lock(mu_);
    ++counters_.accepted;
    refuse = false;
    auto c = find_new_socket();
    if (!c) return c;
    refuse = static_cast<int>(conns_.size()) >= std::max(1, params_.max_connections);
    c->request_since_ns = c->worker_since_ns = steady_ns();
    conns_.push_back(c);
    if (refuse) ++counters_.refused;
    return c;
  }
  // Answers 503 and closes the connection's socket for reading and writing (its worker function
  // then finds it at an end at once).
  static void refuse(const Conn& c) {
    static const std::string body =
        "{\"error\":\"too many connections to the live view; try again\"}";
    const std::string res = "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n"
                            "Retry-After: 1\r\nConnection: close\r\nContent-Length: " +
                            std::to_string(body.size()) + "\r\n\r\n" + body;
    (void)::send(c.watch_fd, res.data(), res.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
    // What the client sent is read first: closing over unread bytes would reset the connection
    // and could take the 503 with it.
    char sink[4096];
    while (::recv(c.watch_fd, sink, sizeof sink, MSG_DONTWAIT) > 0) {
    }
    ::shutdown(c.watch_fd, SHUT_RDWR);
  }
  void set_phase(const ConnPtr& c, Phase phase) {
    if (!c) return;
    std::lock_guard<std::mutex> lock(mu_);
    const int64_t now = steady_ns();
    if (phase == Phase::kReading) {
      // A worker took it (the request clock keeps running from the accept), or an answer went.
      c->worker_since_ns = now;
      if (c->phase == Phase::kHandling) c->request_since_ns = now;
    }
    c->phase = phase;
  }
  void release(const ConnPtr& c) {
    if (!c) return;
    std::lock_guard<std::mutex> lock(mu_);
    conns_.remove(c);
    ::close(c->watch_fd);
  }
  WebViewCounters counters() const {
    std::lock_guard<std::mutex> lock(mu_);
    return counters_;
  }

 private:
  // The socket on port_ that is connected (not listening) and not one the guard holds.
  ConnPtr find_new_socket() {
    if (port_ <= 0) return nullptr;
    std::set<uint64_t> known;
    for (const ConnPtr& c : conns_) known.insert(c->inode);
    DIR* d = ::opendir("/proc/self/fd");
    if (!d) return nullptr;
    ConnPtr found;
    while (dirent* e = ::readdir(d)) {
      char* end = nullptr;
      const long fd = std::strtol(e->d_name, &end, 10);
      if (end == e->d_name || *end != '\0' || fd == ::dirfd(d)) continue;
      struct stat st {};
      if (::fstat(static_cast<int>(fd), &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
      if (known.count(st.st_ino) != 0) continue;
      sockaddr_storage a{};
      socklen_t len = sizeof a;
      if (::getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&a), &len) != 0) continue;
      int local_port = -1;
      if (a.ss_family == AF_INET) local_port = ntohs(reinterpret_cast<sockaddr_in*>(&a)->sin_port);
      if (a.ss_family == AF_INET6) local_port = ntohs(reinterpret_cast<sockaddr_in6*>(&a)->sin6_port);
      if (local_port != port_) continue;
      int listening = 1;
      len = sizeof listening;
      if (::getsockopt(static_cast<int>(fd), SOL_SOCKET, SO_ACCEPTCONN, &listening, &len) != 0 ||
          listening != 0)
        continue;
      const int watch = ::fcntl(static_cast<int>(fd), F_DUPFD_CLOEXEC, 0);
      if (watch < 0) break;
      found = std::make_shared<Conn>();
      found->watch_fd = watch;
      found->inode = st.st_ino;
      break;
    }
    ::closedir(d);
    return found;
  }

  void watch() {
    std::unique_lock<std::mutex> lock(mu_);
    while (!quit_) {
      const int64_t now = steady_ns();
      bool queued = false;
      for (const ConnPtr& c : conns_) queued = queued || (c->phase == Phase::kQueued && !c->cut);
      const int64_t request_ns = int64_t{params_.request_timeout_ms} * 1'000'000;
      const int64_t busy_ns = int64_t{params_.busy_request_timeout_ms} * 1'000'000;
      for (const ConnPtr& c : conns_) {
        if (c->cut || c->phase == Phase::kHandling) continue;
        const bool late = stopping_ || now - c->request_since_ns > request_ns ||
                          (queued && c->phase == Phase::kReading &&
                           now - c->worker_since_ns > busy_ns);
        if (!late) continue;
        ::shutdown(c->watch_fd, SHUT_RDWR);
        c->cut = true;
        ++counters_.timed_out;
      }
      cv_.wait_for(lock, std::chrono::milliseconds(20));
    }
  }

  const WebViewParams& params_;
  int port_ = 0;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::list<ConnPtr> conns_;
  WebViewCounters counters_;
  bool quit_ = false, stopping_ = false;
  std::thread watchdog_;
};

namespace {
// The connection the current worker serves (the route handlers mark its phases).
thread_local ConnectionGuard::ConnPtr tl_conn;

// httplib's thread pool, with every connection registered in the guard and refused ones closed
// on the listening thread, never queued.
class GuardedPool final : public httplib::TaskQueue {
 public:
  GuardedPool(ConnectionGuard& guard, int threads) : guard_(guard), pool_(threads) {}
  void enqueue(std::function<void()> fn) override {
    bool refuse = false;
    ConnectionGuard::ConnPtr c = guard_.admit(refuse);
    if (refuse) {
      ConnectionGuard::refuse(*c);
      fn();  // finds the socket closed: returns at once, closing it
      guard_.release(c);
      return;
    }
    pool_.enqueue([this, c, fn = std::move(fn)] {
      guard_.set_phase(c, ConnectionGuard::Phase::kReading);
      tl_conn = c;
      fn();
      tl_conn = nullptr;
      guard_.release(c);
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  ConnectionGuard& guard_;
  httplib::ThreadPool pool_;
};
}  // namespace

HttpServer::HttpServer(const WebViewParams& params)
    : params_(params), guard_(std::make_unique<ConnectionGuard>(params)) {
  const int threads = std::max(1, params_.threads);
  ConnectionGuard& guard = *guard_;
  server_.new_task_queue = [&guard, threads] { return new GuardedPool(guard, threads); };
  // A whole request has arrived: the connection is being answered, not waited for.
  server_.set_pre_routing_handler([&guard](const httplib::Request&, httplib::Response&) {
    guard.set_phase(tl_conn, ConnectionGuard::Phase::kHandling);
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // The answer went out: the connection waits for its next request (keep-alive).
  server_.set_logger([&guard](const httplib::Request&, const httplib::Response&) {
    guard.set_phase(tl_conn, ConnectionGuard::Phase::kReading);
  });
  server_.set_write_timeout(std::max(1, params_.write_timeout_s), 0);
  server_.set_read_timeout(5, 0);
  // The page polls over one connection; an idle one frees its worker after 2 s.
  server_.set_keep_alive_timeout(2);
  server_.set_keep_alive_max_count(100);
  // httplib sets SO_REUSEPORT by default, so a second server on the same port would bind too and
  // take half the connections. SO_REUSEADDR alone still allows a restart over TIME_WAIT.
  server_.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  server_.set_default_headers({{"Cache-Control", "no-store"}, {"X-Content-Type-Options", "nosniff"}});
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::start() {
  const std::string where = host_port(params_.host, params_.port);
  if (params_.port < 0 || params_.port > 65535)
    throw std::runtime_error("web view: cannot listen on " + where + ": not a TCP port");
  errno = 0;
  int bound = -1;
  if (params_.port == 0) {
    bound = server_.bind_to_any_port(params_.host);
  } else if (server_.bind_to_port(params_.host, params_.port)) {
    bound = params_.port;
  }
  if (bound <= 0) {
    const int err = errno;
    throw std::runtime_error("web view: cannot listen on " + where + ": " +
                             (err != 0 ? std::strerror(err) : "address not available"));
  }
  port_ = bound;
  started_ = true;
  guard_->set_port(bound);
  guard_->start_watchdog();
  thread_ = std::thread([this] {
    server_.listen_after_bind();
    listen_returned_ = true;
  });
  // httplib's stop() does nothing until the accept loop runs, so wait for it: a stop() right
  // after start() must not leave the thread listening for ever.
  while (!server_.is_running() && !listen_returned_)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (!server_.is_running() && listen_returned_) {
    thread_.join();
    guard_->stop_watchdog();
    throw std::runtime_error("web view: the server on " + where + " stopped at once");
  }
}

void HttpServer::stop() {
  if (!thread_.joinable()) return;
  guard_->close_all_waiting();  // a slow client must not hold up the workers' join
  server_.stop();
  thread_.join();
  guard_->stop_watchdog();
}

WebViewCounters HttpServer::counters() const { return guard_->counters(); }

}  // namespace armtwin::experiments::twin::web_detail
