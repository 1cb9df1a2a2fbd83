// The web view's connections: where it listens, and viewers that stall, trickle or crowd it.
#include "experiments/twin/web/web_view.hpp"
#include "web_test_util.hpp"

#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <mutex>
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace armtwin::experiments::twin {
namespace {

using nlohmann::json;

// The local address of the listening TCP socket on `port`, from /proc/net/tcp (hex, as the
// kernel writes it: 0100007F is 127.0.0.1), or "" if none.
std::string listening_address(int port) {
  std::ifstream in("/proc/net/tcp");
  std::string line;
  std::getline(in, line);  // header
  char want[8];
  std::snprintf(want, sizeof want, "%04X", port);
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string slot, local, remote, state;
    f >> slot >> local >> remote >> state;
    const auto colon = local.find(':');
    if (state == "0A" && local.substr(colon + 1) == want) return local.substr(0, colon);
  }
  return "";
}

TEST(WebView, GivenDefaultParams_WhenStarted_ThenItListensOnLoopbackOnly) {
  // GIVEN the default address
  LiveFeed feed;
  WebView view(feed, any_port());
  EXPECT_EQ(WebViewParams{}.host, "127.0.0.1");
  EXPECT_EQ(WebViewParams{}.port, 9760);
  // WHEN
  view.start();
  // THEN the kernel has it listening on 127.0.0.1, not on every address
  ASSERT_GT(view.port(), 0);
  EXPECT_TRUE(view.running());
  EXPECT_EQ(listening_address(view.port()), "0100007F");
  EXPECT_EQ(view.url(), "http://127.0.0.1:" + std::to_string(view.port()) + "/");
  // and stop() ends it
  view.stop();
  EXPECT_FALSE(view.running());
  EXPECT_EQ(listening_address(view.port()), "");
}

TEST(WebView, GivenAPortInUse_WhenASecondViewStarts_ThenItThrowsNamingHostAndPort) {
  // GIVEN a view holding a port
  LiveFeed feed;
  WebView first(feed, any_port());
  first.start();
  WebViewParams p;
  p.port = first.port();
  WebView second(feed, p);
  // WHEN / THEN
  try {
    second.start();
    FAIL() << "a second server bound port " << p.port;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(p.port)), std::string::npos)
        << e.what();
  }
  // An address that is not this machine's fails the same way.
  WebViewParams bad;
  bad.host = "203.0.113.7";
  bad.port = 0;
  WebView third(feed, bad);
  EXPECT_THROW(third.start(), std::runtime_error);
}

// A TCP connection to the view on loopback; rcvbuf_bytes > 0 sets a small receive buffer first
// (before connecting, so the window is small from the start). -1 if it cannot connect.
int connect_raw(int port, int rcvbuf_bytes = 0) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (rcvbuf_bytes > 0) ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof rcvbuf_bytes);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// A raw TCP client that sends one request and then never reads its answer.
int stalled_viewer(int port, const std::string& path) {
  const int fd = connect_raw(port, 4096);
  if (fd < 0) return -1;
  const std::string req = "GET " + path + " HTTP/1.1\r\nHost: x\r\n\r\n";
  (void)::send(fd, req.data(), req.size(), 0);
  return fd;
}

TEST(WebView, GivenViewersThatStopReading_WhenTheReceiverPublishes_ThenItIsNeverHeldUp) {
  // GIVEN a full feed and more stalled viewers than the server has threads, each asking for the
  // largest response and reading none of it
  LiveFeed feed(20000);
  uint64_t next = 0;
  for (; next < 20000; ++next) feed.publish(synthetic_sample(next, 20.0));
  WebViewParams p = any_port();
  p.threads = 2;
  p.write_timeout_s = 1;
  WebView view(feed, p);
  view.start();
  std::vector<int> viewers;
  for (int i = 0; i < 6; ++i)
    viewers.push_back(stalled_viewer(view.port(), "/api/points?max=5000"));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // WHEN the receiver publishes 20,000 more frames
  const auto t0 = std::chrono::steady_clock::now();
  double worst_ms = 0.0;
  for (int i = 0; i < 20000; ++i, ++next) {
    const auto a = std::chrono::steady_clock::now();
    feed.publish(synthetic_sample(next, 20.0));
    worst_ms = std::max(
        worst_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // THEN it ran at its own pace: no publish waited on a viewer (the write time-out is 1 s; a
  // blocked receiver would show a wait of that order), and the feed holds the new frames
  EXPECT_LT(worst_ms, 250.0);
  EXPECT_LT(total_s, 2.0);
  LivePoint last;
  ASSERT_TRUE(feed.latest(last));
  EXPECT_EQ(last.index, next - 1);
  // and once the stalled viewers are dropped, a fresh one is served
  for (int fd : viewers)
    if (fd >= 0) ::close(fd);
  httplib::Client cli("127.0.0.1", view.port());
  cli.set_read_timeout(10, 0);
  EXPECT_EQ(get_json(cli, "/api/status")["latest_index"], next - 1);
  view.stop();  // returns: nothing waits for ever on a viewer
}

// True once the server has closed `fd` (a read gives 0 or a reset; what it sent first is read
// into *got); waits at most timeout_ms.
bool closed_by_server(int fd, int timeout_ms, std::string* got = nullptr) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          end - std::chrono::steady_clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) <= 0) return false;
    char buf[512];
    const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno == ECONNRESET)) return true;
    if (n > 0 && got) got->append(buf, static_cast<std::size_t>(n));
  }
}

// Clients that send their request head one header line at a time, every 0.5 s, and never end
// it (a slow-loris), on a thread of their own until the server closes them or stop().
class SlowLoris {
 public:
  SlowLoris(int port, int n) {
    for (int i = 0; i < n; ++i) fds_.push_back(connect_raw(port));
    thread_ = std::thread([this] {
      const std::string start = "GET /api/status HTTP/1.1\r\nHost: x\r\n";
      for (int fd : fds_) (void)::send(fd, start.data(), start.size(), MSG_NOSIGNAL);
      for (int k = 0; !stop_; ++k) {
        for (int j = 0; j < 5 && !stop_; ++j) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const std::string line = "X-Slow-" + std::to_string(k) + ": 1\r\n";
        for (int fd : fds_) (void)::send(fd, line.data(), line.size(), MSG_NOSIGNAL);
      }
    });
  }
  ~SlowLoris() {
    stop();
    for (int fd : fds_) if (fd >= 0) ::close(fd);
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  const std::vector<int>& fds() const { return fds_; }

 private:
  std::vector<int> fds_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(WebView, GivenSlowLorisClientsAndAFullPool_WhenAFreshViewerAsks_ThenItIsAnsweredAndTheSlowOnesAreClosed) {
  // GIVEN a view with 4 workers, 8 clients sending a header line every 0.5 s, and 4 more that
  // connect and send nothing: more held connections than workers
  LiveFeed feed;
  for (uint64_t i = 0; i < 10; ++i) feed.publish(synthetic_sample(i, 30.0));
  WebViewParams p = any_port();
  p.threads = 4;
  p.request_timeout_ms = 2000;
  WebView view(feed, p);
  view.start();
  SlowLoris loris(view.port(), 8);
  std::vector<int> idle;
  for (int i = 0; i < 4; ++i) idle.push_back(connect_raw(view.port()));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // all of them taken in
  // WHEN a fresh viewer asks for the status, giving up after 3 s
  httplib::Client cli("127.0.0.1", view.port());
  cli.set_connection_timeout(3, 0);
  cli.set_read_timeout(3, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto res = cli.Get("/api/status");
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("status_ms_under_12_slow_clients", std::to_string(ms));
  std::cout << "/api/status under 8 slow-loris + 4 idle clients: " << ms << " ms\n";
  // THEN it is answered
  ASSERT_TRUE(res) << "no answer: " << httplib::to_string(res.error());
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(json::parse(res->body)["latest_index"], 9);
  // and every slow and idle client was closed by the server, its request never whole
  for (int fd : loris.fds()) EXPECT_TRUE(closed_by_server(fd, 3000)) << "slow client " << fd;
  for (int fd : idle) EXPECT_TRUE(closed_by_server(fd, 3000)) << "idle client " << fd;
  EXPECT_GE(view.counters().timed_out, 12u);
  loris.stop();
  for (int fd : idle) ::close(fd);
}

TEST(WebView, GivenMaxConnectionsHeld_WhenOneMoreConnects_ThenItGets503AndTheViewServesOnceTheyGo) {
  // GIVEN a view holding at most 4 connections, and 4 idle ones connected (a long request time-out,
  // so that none is closed for being slow meanwhile)
  LiveFeed feed;
  WebViewParams p = any_port();
  p.threads = 2;
  p.max_connections = 4;
  p.request_timeout_ms = 20000;
  p.busy_request_timeout_ms = 20000;
  WebView view(feed, p);
  view.start();
  std::vector<int> held;
  for (int i = 0; i < 4; ++i) held.push_back(connect_raw(view.port()));
  for (int i = 0; i < 200 && view.counters().accepted < 4; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(view.counters().accepted, 4u);
  // WHEN a fifth asks
  const int fifth = connect_raw(view.port());
  const std::string req = "GET /api/status HTTP/1.1\r\nHost: x\r\n\r\n";
  (void)::send(fifth, req.data(), req.size(), MSG_NOSIGNAL);
  std::string answer;
  // THEN it is told 503 and closed at once, and counted
  EXPECT_TRUE(closed_by_server(fifth, 2000, &answer));
  EXPECT_EQ(answer.rfind("HTTP/1.1 503", 0), 0u) << answer;
  EXPECT_EQ(view.counters().refused, 1u);
  ::close(fifth);
  // WHEN the held ones go THEN a viewer is served again
  for (int fd : held) ::close(fd);
  httplib::Client cli("127.0.0.1", view.port());
  cli.set_read_timeout(5, 0);
  json s;
  for (int i = 0; i < 100; ++i) {  // until the server has seen them close
    const auto res = cli.Get("/api/status");
    if (res && res->status == 200) {
      s = json::parse(res->body);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(s.is_null());
  EXPECT_GE(s["server"]["refused"], 1);
}

TEST(WebView, GivenAStreamThatStopped_WhenStatusIsFetched_ThenItSaysHowLongAgoAndTheRateIsZero) {
  // GIVEN 10 frames of a 500 Hz stream, published over a second ago
  LiveFeed feed;
  WebView view(feed, any_port());
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  EXPECT_TRUE(get_json(cli, "/api/status")["frame_age_s"].is_null());  // none yet
  for (uint64_t i = 0; i < 10; ++i) feed.publish(synthetic_sample(i, 30.0));
  EXPECT_NEAR(get_json(cli, "/api/status")["rate_hz"].get<double>(), 500.0, 1e-6);
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  // WHEN
  const json s = get_json(cli, "/api/status");
  // THEN the frames' age is past the second, the rate over the last second 0, and the delivery
  // by sequence numbers (0..9, none missing) is there
  EXPECT_GE(s["frame_age_s"].get<double>(), 1.2);
  EXPECT_EQ(s["rate_hz"], 0.0);
  EXPECT_EQ(s["delivery"]["received"], 10);
  EXPECT_EQ(s["delivery"]["expected"], 10);
  EXPECT_EQ(s["delivery"]["missing"], 0);
  EXPECT_TRUE(s["delivery"]["missing_after_last"].is_null());
}

}  // namespace
}  // namespace armtwin::experiments::twin
