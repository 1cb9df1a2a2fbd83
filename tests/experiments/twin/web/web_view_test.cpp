// The web view's HTTP API, through httplib's client, against a server on a free port.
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

WebViewParams any_port() {
  WebViewParams p;
  p.port = 0;
  return p;
}

json get_json(httplib::Client& cli, const std::string& path, int expect_status = 200) {
  const auto res = cli.Get(path);
  if (!res) throw std::runtime_error(path + ": " + httplib::to_string(res.error()));
  EXPECT_EQ(res->status, expect_status) << path << ": " << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << path;
  return json::parse(res->body);
}

TEST(WebView, GivenCountersInTheFeed_WhenStatusIsFetched_ThenTheJsonHasEveryOne) {
  // GIVEN a feed with a source, distinct counters and 10 points
  LiveFeed feed(100);
  IngestCounters c;
  c.link.frames = 1001;
  c.link.garbage_bytes = 17;
  c.link.bad_header = 3;
  c.link.crc_errors = 5;
  c.link.truncated = 2;
  c.link.lost = 7;
  c.link.out_of_order = 1;
  c.bytes = 88088;
  c.accepted = 990;
  c.rejected = 11;
  c.other_types = 4;
  c.gaps = 6;
  c.longest_gap_us = 12000;
  c.time_backwards = 9;
  feed.set_counters(c);
  feed.set_source("udp://127.0.0.1:9750");
  for (uint64_t i = 0; i < 10; ++i) feed.publish(synthetic_sample(i, 30.0));
  WebView view(feed, any_port());
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  // WHEN
  const json s = get_json(cli, "/api/status");
  // THEN
  EXPECT_EQ(s["source"], "udp://127.0.0.1:9750");
  EXPECT_EQ(s["running"], true);
  EXPECT_NEAR(s["rate_hz"].get<double>(), 500.0, 1e-6);
  EXPECT_EQ(s["latest_index"], 9);
  EXPECT_EQ(s["image"]["id"], 0);
  const json& k = s["counters"];
  EXPECT_EQ(k["link"]["frames"], 1001);
  EXPECT_EQ(k["link"]["garbage_bytes"], 17);
  EXPECT_EQ(k["link"]["bad_header"], 3);
  EXPECT_EQ(k["link"]["crc_errors"], 5);
  EXPECT_EQ(k["link"]["truncated"], 2);
  EXPECT_EQ(k["link"]["lost"], 7);
  EXPECT_EQ(k["link"]["out_of_order"], 1);
  EXPECT_EQ(k["bytes"], 88088);
  EXPECT_EQ(k["accepted"], 990);
  EXPECT_EQ(k["rejected"], 11);
  EXPECT_EQ(k["other_types"], 4);
  EXPECT_EQ(k["gaps"], 6);
  EXPECT_EQ(k["longest_gap_us"], 12000);
  EXPECT_EQ(k["time_backwards"], 9);

  // WHEN the source ends THEN the status says so
  feed.set_running(false);
  EXPECT_EQ(get_json(cli, "/api/status")["running"], false);
}

TEST(WebView, GivenPublishedPoints_WhenPointsAfterNAreFetched_ThenExactlyThoseAfterNArrive) {
  // GIVEN 50 points, point i with elbow flexion i/4 deg, pronation 10, carrying -3 deg
  LiveFeed feed(1000);
  for (uint64_t i = 0; i < 50; ++i) feed.publish(synthetic_sample(i, 0.25 * i, 10.0, -3.0));
  WebView view(feed, any_port());
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  // WHEN
  const json p = get_json(cli, "/api/points?after=41");
  // THEN points 42..49, oldest first, in columns
  EXPECT_EQ(p["after"], 41);
  EXPECT_EQ(p["count"], 8);
  EXPECT_EQ(p["first"], 42);
  EXPECT_EQ(p["last"], 49);
  ASSERT_EQ(p["elbow_flexion_deg"].size(), 8u);
  ASSERT_EQ(p["t_s"].size(), 8u);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(p["elbow_flexion_deg"][k].get<double>(), 0.25 * (42 + k), 1e-3);
    EXPECT_NEAR(p["t_s"][k].get<double>(), 2e-3 * (42 + k), 1e-9);
    EXPECT_NEAR(p["pronation_deg"][k].get<double>(), 10.0, 1e-3);
    EXPECT_NEAR(p["carrying_deg"][k].get<double>(), -3.0, 1e-3);
    EXPECT_NEAR(p["elbow_flexion_paper_deg"][k].get<double>(), 0.25 * (42 + k), 1e-3);
  }
  for (const char* col : {"ua_roll_deg", "ua_pitch_deg", "ua_yaw_deg", "fa_roll_deg",
                          "fa_pitch_deg", "fa_yaw_deg", "flags", "carrying_deg"})
    EXPECT_EQ(p[col].size(), 8u) << col;
  // Numbers print short: 0.001 deg steps, not float noise.
  const auto raw = cli.Get("/api/points?after=48");
  ASSERT_TRUE(raw);
  EXPECT_NE(raw->body.find("\"elbow_flexion_deg\":[12.25]"), std::string::npos) << raw->body;

  // WHEN nothing is newer, or max= limits, or after= is absent
  const json none = get_json(cli, "/api/points?after=49");
  const json newest = get_json(cli, "/api/points?after=10&max=3");
  const json all = get_json(cli, "/api/points");
  // THEN nothing; the 3 newest; everything held (the default max is above 50)
  EXPECT_EQ(none["count"], 0);
  EXPECT_TRUE(none["first"].is_null());
  EXPECT_EQ(none["elbow_flexion_deg"].size(), 0u);
  EXPECT_EQ(newest["count"], 3);
  EXPECT_EQ(newest["first"], 47);
  EXPECT_EQ(all["count"], 50);
  EXPECT_EQ(all["first"], 0);
  EXPECT_TRUE(all["after"].is_null());
}

TEST(WebView, GivenMorePointsThanTheCap_WhenAViewerAsksForEverything_ThenTheResponseIsBounded) {
  // GIVEN more points held than one response may carry
  const std::size_t n = WebView::kMaxPointsPerResponse + 2000;
  LiveFeed feed(n);
  for (uint64_t i = 0; i < n; ++i) feed.publish(synthetic_sample(i, 45.0));
  WebView view(feed, any_port());
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  // WHEN
  const json p = get_json(cli, "/api/points?after=0&max=1000000000");
  // THEN the newest kMaxPointsPerResponse
  EXPECT_EQ(p["count"], WebView::kMaxPointsPerResponse);
  EXPECT_EQ(p["last"], n - 1);
  EXPECT_EQ(p["first"], n - WebView::kMaxPointsPerResponse);
}

TEST(WebView, GivenABadQueryParameter_WhenPointsAreFetched_Then400SaysWhichAndWhy) {
  // GIVEN
  LiveFeed feed;
  feed.publish(synthetic_sample(0, 1.0));
  WebView view(feed, any_port());
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  // WHEN / THEN each bad value names its parameter and what it should be
  for (const std::string q : {"after=abc", "after=-1", "after=", "after=12x", "after=1e3"}) {
    const json e = get_json(cli, "/api/points?" + q, 400);
    const std::string msg = e["error"];
    EXPECT_NE(msg.find("after: expected a non-negative integer"), std::string::npos) << q << ": " << msg;
  }
  for (const std::string q : {"max=0", "max=lots", "after=3&max=-5"}) {
    const json e = get_json(cli, "/api/points?" + q, 400);
    const std::string msg = e["error"];
    EXPECT_NE(msg.find("max: expected a positive integer"), std::string::npos) << q << ": " << msg;
  }
  // An unknown path is a JSON 404 too.
  const json e = get_json(cli, "/api/nothing", 404);
  EXPECT_NE(e["error"].get<std::string>().find("/api/nothing"), std::string::npos);
}

TEST(WebView, GivenAPublishedImage_WhenArmPngIsFetched_ThenItIsThoseBytesAndNotCached) {
  // GIVEN a feed without an image yet
  LiveFeed feed;
  WebView view(feed, any_port());
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  // WHEN / THEN before the first: 404, and the meta says id 0
  const auto before = cli.Get("/api/arm.png");
  ASSERT_TRUE(before);
  EXPECT_EQ(before->status, 404);
  EXPECT_EQ(get_json(cli, "/api/image")["id"], 0);

  // WHEN two images are published (bytes with zeros in them: the body is binary)
  const std::vector<uint8_t> first{0x89, 'P', 'N', 'G', 0, 1, 2, 3};
  const std::vector<uint8_t> second{0x89, 'P', 'N', 'G', 0, 0, 0xff, 0xfe, 9, 8, 7};
  feed.publish_image(std::make_shared<const std::vector<uint8_t>>(first), 10);
  feed.publish_image(std::make_shared<const std::vector<uint8_t>>(second), 25);
  const auto res = cli.Get("/api/arm.png");
  // THEN the latest, byte for byte, with its id and never cached
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(res->get_header_value("Cache-Control"), "no-store");
  EXPECT_EQ(res->get_header_value("X-Image-Id"), "2");
  EXPECT_EQ(res->get_header_value("X-Sample-Index"), "25");
  EXPECT_EQ(res->body, std::string(second.begin(), second.end()));
  const json meta = get_json(cli, "/api/image");
  EXPECT_EQ(meta["id"], 2);
  EXPECT_EQ(meta["sample_index"], 25);
  EXPECT_EQ(meta["bytes"], second.size());
}

TEST(WebView, GivenATitle_WhenThePageIsFetched_ThenItIsSelfContainedHtmlWithTheTitleEscaped) {
  // GIVEN
  LiveFeed feed;
  WebViewParams p = any_port();
  p.title = "bench <2> & co";
  WebView view(feed, p);
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  // WHEN
  const auto res = cli.Get("/");
  // THEN
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(res->body.find("<title>bench &lt;2&gt; &amp; co</title>"), std::string::npos);
  EXPECT_EQ(res->body.find("{{title}}"), std::string::npos);
  // Nothing from elsewhere: no script, style or image fetched from another host.
  for (const char* ext : {"src=\"http", "href=\"http", "src='http", "@import", "url(http"})
    EXPECT_EQ(res->body.find(ext), std::string::npos) << ext;
  EXPECT_NE(res->body.find("/api/points"), std::string::npos);
}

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

// A raw TCP client that sends one request and then never reads its answer.
int stalled_viewer(int port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  int small = 4096;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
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

int connect_raw(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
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
