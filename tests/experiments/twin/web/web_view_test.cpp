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
  // Updates come pushed over the event stream; the scripts from this server.
  EXPECT_NE(res->body.find("new EventSource('/api/events')"), std::string::npos);
  for (const char* js : {"<script src=\"/js/three.min.js\">", "<script src=\"/js/OrbitControls.js\">",
                         "<script src=\"/js/chart.min.js\">"})
    EXPECT_NE(res->body.find(js), std::string::npos) << js;
}

// GET url answers 200 with the bytes of the file at path, byte for byte, as JavaScript.
void expect_script_is_file(httplib::Client& cli, const std::string& url, const std::string& path) {
  const auto res = cli.Get(url);
  ASSERT_TRUE(res) << url;
  EXPECT_EQ(res->status, 200) << url;
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  std::ifstream in(path, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(file.empty()) << path;
  EXPECT_TRUE(res->body == file) << url;
}

TEST(WebView, GivenDebiansScripts_WhenTheyAreFetched_ThenTheyAreThoseFilesByteForByte) {
  // GIVEN
  LiveFeed feed;
  WebView view(feed, any_port());
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  for (const WebView::Script& sc : WebView::kScripts) {
    // WHEN it is fetched, THEN it is Debian's file
    expect_script_is_file(cli, std::string("/js/") + sc.url_name,
                          std::string("/usr/share/javascript/") + sc.file);
  }
  EXPECT_EQ(get_json(cli, "/js/nothing.js", 404)["error"], "no script /js/nothing.js");
}

TEST(WebView, GivenThePage_WhenItsOwnScriptsAreFetched_ThenTheyAreTheFilesBesideIndexHtml) {
  // GIVEN the page as served, its own scripts named after Debian's (they use THREE and Chart),
  // state.js first (the others use its state and history)
  LiveFeed feed;
  WebView view(feed, any_port());
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  std::string page;
  if (const auto res = cli.Get("/")) page = res->body;
  std::size_t after = page.find("<script src=\"/js/chart.min.js\">");
  ASSERT_NE(after, std::string::npos);
  for (const char* name : {"state.js", "scene.js", "plots.js", "status.js"}) {
    const std::size_t at = page.find(std::string("<script src=\"/js/") + name + "\">");
    EXPECT_NE(at, std::string::npos) << name;
    EXPECT_GT(at, after) << name << " comes after the scripts it uses";
    after = at;
    // WHEN it is fetched, THEN it is experiments/twin/web/<name>
    const std::string file = std::string(ARMTWIN_SOURCE_DIR "/experiments/twin/web/") + name;
    expect_script_is_file(cli, std::string("/js/") + name, file);
  }
}

TEST(WebView, GivenNoScriptsWhereLooked_WhenStarted_ThenTheErrorNamesTheFileAndItsPackage) {
  // GIVEN a javascript_dir without three.js or Chart.js
  const std::string empty = ::testing::TempDir() + "armtwin_no_js_" + std::to_string(::getpid());
  std::filesystem::create_directories(empty);
  LiveFeed feed;
  WebViewParams p = any_port();
  p.javascript_dir = empty;
  WebView view(feed, p);
  // WHEN / THEN
  try {
    view.start();
    ADD_FAILURE() << "started without its scripts";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(empty + "/three/build/three.min.js"), std::string::npos) << msg;
    EXPECT_NE(msg.find("libjs-three"), std::string::npos) << msg;
  }
  EXPECT_FALSE(view.running());
  std::filesystem::remove_all(empty);
}

TEST(WebView, GivenTheArmUrdfAndTiltedMounts_WhenArmJsonIsFetched_ThenLinksSegmentsAndSitesAreThere) {
  // GIVEN models/arm.urdf, the upper-arm node turned 90 deg about its z and 1 cm further up
  LiveFeed feed;
  WebViewParams p = any_port();
  p.arm_urdf_path = std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf";
  p.upper_arm_mount.misalignment_rpy_rad = {0.0, 0.0, 1.5707963267948966};
  p.upper_arm_mount.offset_m = {0.0, 0.0, 0.01};
  WebView view(feed, p);
  view.start();
  httplib::Client cli("127.0.0.1", view.port());
  // WHEN
  const json a = get_json(cli, "/api/arm.json");
  // THEN the URDF text itself, and (from the file's origins) each link's segment and pose in it
  EXPECT_EQ(a["available"], true);
  EXPECT_NE(a["urdf"].get<std::string>().find("<robot name=\"armtwin_arm\">"), std::string::npos);
  EXPECT_EQ(a["links"]["torso"]["segment"], "world");
  EXPECT_EQ(a["links"]["upper_arm"]["segment"], "upper_arm");
  EXPECT_EQ(a["links"]["elbow_link"]["segment"], "upper_arm");
  EXPECT_EQ(a["links"]["forearm"]["segment"], "forearm");
  EXPECT_EQ(a["links"]["hand"]["segment"], "forearm");
  EXPECT_EQ(a["links"]["elbow_link"]["p_m"], json::array({0.3255, 0.0, 0.0}));
  EXPECT_EQ(a["links"]["hand"]["p_m"], json::array({0.2555, 0.0, 0.0}));
  EXPECT_EQ(a["links"]["hand"]["q_wxyz"], json::array({1.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(a["shoulder_W_m"], json::array({0.0, 0.0, 0.0}));
  EXPECT_EQ(a["elbow_U_m"], json::array({0.3255, 0.0, 0.0}));
  // and the nodes 3 cm before the elbow and the wrist, the upper one turned: cos 45, sin 45 about z
  const json& su = a["sites"]["upper_arm"];
  EXPECT_NEAR(su["p_m"][0].get<double>(), 0.2955, 1e-9);
  EXPECT_NEAR(su["p_m"][2].get<double>(), 0.01, 1e-9);
  EXPECT_NEAR(su["q_BS_wxyz"][0].get<double>(), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(su["q_BS_wxyz"][3].get<double>(), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(a["sites"]["forearm"]["p_m"][0].get<double>(), 0.2255, 1e-9);
  EXPECT_EQ(a["sites"]["forearm"]["q_BS_wxyz"], json::array({1.0, 0.0, 0.0, 0.0}));

  // WHEN no URDF is given THEN the page is told there is no arm
  LiveFeed feed2;
  WebView bare(feed2, any_port());
  bare.start();
  httplib::Client cli2("127.0.0.1", bare.port());
  EXPECT_EQ(get_json(cli2, "/api/arm.json"), json({{"available", false}}));
}

// The events of a text/event-stream body: (event name, data) pairs.
std::vector<std::pair<std::string, std::string>> sse_events(const std::string& body);

TEST(WebView, GivenMorePointsHeldThanOneEventCarries_WhenAViewerConnects_ThenItGetsThemAllInOrder) {
  // GIVEN 2.5 events' worth of points held
  const uint64_t n = 2 * WebView::kMaxPointsPerResponse + 2500;
  LiveFeed feed(20000);
  for (uint64_t i = 0; i < n; ++i) feed.publish(synthetic_sample(i, 30.0));
  WebView view(feed, any_port());
  view.start();
  // WHEN a viewer reads the stream until the last point came
  std::string body;
  httplib::Client cli("127.0.0.1", view.port());
  cli.set_read_timeout(30, 0);
  const std::string last = "\"last\":" + std::to_string(n - 1);
  cli.Get("/api/events", [&](const char* data, std::size_t len) {
    body.append(data, len);
    // Until the event holding the last point is whole.
    const std::size_t at = body.find(last);
    return at == std::string::npos || body.find("\n\n", at) == std::string::npos;
  });
  // THEN every point held came once, oldest first, in pieces of at most kMaxPointsPerResponse
  std::vector<uint64_t> firsts;
  uint64_t expect = 0;
  for (const auto& [event, data] : sse_events(body)) {
    if (event != "points") continue;
    const json p = json::parse(data);
    EXPECT_EQ(p["first"], expect);
    EXPECT_LE(p["count"].get<std::size_t>(), WebView::kMaxPointsPerResponse);
    firsts.push_back(p["first"]);
    expect = p["last"].get<uint64_t>() + 1;
  }
  EXPECT_EQ(expect, n);
  EXPECT_GE(firsts.size(), 3u);
}

std::vector<std::pair<std::string, std::string>> sse_events(const std::string& body) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t at = 0;
  for (std::size_t end; (end = body.find("\n\n", at)) != std::string::npos; at = end + 2) {
    std::istringstream block(body.substr(at, end - at));
    std::string line, event = "message", data;
    while (std::getline(block, line)) {
      if (line.rfind("event: ", 0) == 0) event = line.substr(7);
      if (line.rfind("data: ", 0) == 0) data += line.substr(6);
    }
    if (!data.empty()) out.emplace_back(event, data);
  }
  return out;
}

TEST(WebView, GivenFramesWithTruth_WhenTheEventStreamIsRead_ThenItPushesPointsQuaternionsTruthAndStatus) {
  // GIVEN 30 frames; frame i with q_WU a turn of i/100 rad about z, and truth for frames 20..29
  LiveFeed feed;
  for (uint64_t i = 0; i < 30; ++i) {
    TwinSample s = synthetic_sample(i, 30.0);
    const double h = 0.005 * static_cast<double>(i);
    s.frame.q_WU[0] = static_cast<float>(std::cos(h));
    s.frame.q_WU[3] = static_cast<float>(std::sin(h));
    FrameTruth t;
    t.q_WF[0] = 0.0;
    t.q_WF[1] = 1.0;
    t.elbow_flexion_rad = 0.5;
    feed.publish(s, i >= 20 ? &t : nullptr);
  }
  WebView view(feed, any_port());
  view.start();
  // WHEN a viewer reads the stream until 40 points came, 10 of them published while it reads
  std::mutex mu;
  std::string body;
  std::atomic<bool> got_end{false};
  std::thread reader([&] {
    httplib::Client cli("127.0.0.1", view.port());
    cli.set_read_timeout(30, 0);
    const auto res = cli.Get("/api/events?after=4", [&](const char* data, std::size_t n) {
      std::lock_guard<std::mutex> lock(mu);
      body.append(data, n);
      got_end = body.find("event: end") != std::string::npos;
      return !got_end;
    });
  });
  const auto wait_for = [&](const std::string& text) {
    for (int spins = 0; spins < 3000; ++spins) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (body.find(text) != std::string::npos) return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  };
  wait_for("\"last\":29");
  for (uint64_t i = 30; i < 40; ++i) feed.publish(synthetic_sample(i, 31.0));
  wait_for("\"last\":39");
  // and the server stops under it
  view.stop();
  reader.join();
  // THEN the points after 4 came, in order, each once, with the quaternions as sent, the truth
  // columns where known (null before), a status first, and the stream's end
  const auto events = sse_events(body);
  ASSERT_FALSE(events.empty()) << body.substr(0, 500);
  EXPECT_EQ(events.front().first, "status");
  EXPECT_EQ(events.back().first, "end");
  EXPECT_TRUE(got_end);
  std::vector<uint64_t> indices;
  bool truth_checked = false;
  for (const auto& [event, data] : events) {
    if (event != "points") continue;
    const json p = json::parse(data);
    for (std::size_t k = 0; k < p["count"].get<std::size_t>(); ++k) {
      const uint64_t i = p["first"].get<uint64_t>() + k;
      indices.push_back(i);
      if (i >= 30) continue;
      const double h = 0.005 * static_cast<double>(i);
      EXPECT_NEAR(p["q_WU"][k][0].get<double>(), std::cos(h), 1e-6);
      EXPECT_NEAR(p["q_WU"][k][3].get<double>(), std::sin(h), 1e-6);
      EXPECT_EQ(p["q_WF"][k], json::array({1.0, 0.0, 0.0, 0.0}));
      if (i < 20) {
        EXPECT_TRUE(p["q_WF_true"][k].is_null()) << i;
      } else {
        EXPECT_EQ(p["q_WF_true"][k], json::array({0.0, 1.0, 0.0, 0.0})) << i;
        EXPECT_NEAR(p["elbow_flexion_true_deg"][k].get<double>(), 28.648, 1e-3) << i;
        truth_checked = true;
      }
    }
  }
  EXPECT_TRUE(truth_checked);
  std::vector<uint64_t> want;
  for (uint64_t i = 5; i < 40; ++i) want.push_back(i);
  EXPECT_EQ(indices, want);
}

}  // namespace
}  // namespace armtwin::experiments::twin
