// The live page in a real browser: headless Chromium against a WebView fed at 500 Hz by a thread,
// checked through the DOM it dumps (the page keeps its state in data-* attributes and ids) and a
// screenshot. Chromium missing is a failure, not a skip: .ci/install installs it.
#include "experiments/twin/web/web_view.hpp"
#include "firmware/node/health.hpp"
#include "sim/render/image.hpp"
#include "web_test_util.hpp"

#include <sys/wait.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace armtwin::experiments::twin {
namespace {

namespace fs = std::filesystem;

constexpr double kElbowDeg = 37.5, kPronationDeg = 12.25, kCarryingDeg = 4.0;
constexpr int kImageWidth = 160, kImageHeight = 120;

// One directory per test and process: ctest runs the tests in parallel, and two build trees may
// run theirs at once.
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / "armtwin_web_browser_test" /
                     (std::string(info->name()) + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string chromium_binary() {
  const char* env = std::getenv("ARMTWIN_CHROMIUM");
  return env && *env ? env : "/usr/bin/chromium";
}

// A small PNG of the kind the mirror publishes: a gradient with a dark bar across it.
std::shared_ptr<const std::vector<uint8_t>> test_png() {
  sim::render::Image im;
  im.width = kImageWidth;
  im.height = kImageHeight;
  im.rgb.resize(static_cast<size_t>(im.width) * im.height * 3);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      uint8_t* px = &im.rgb[3 * (static_cast<size_t>(y) * im.width + x)];
      const bool bar = y > 50 && y < 70 && x > 20 && x < 140;
      px[0] = bar ? 40 : static_cast<uint8_t>(100 + x / 2);
      px[1] = bar ? 40 : static_cast<uint8_t>(120 + y);
      px[2] = bar ? 60 : 220;
    }
  return std::make_shared<const std::vector<uint8_t>>(sim::render::encode_png(im));
}

// The receiver and the mirror, as threads: 500 frames/s of device and wall time holding the
// known joint angles, and the image republished 10 times a second.
class SyntheticTwin {
 public:
  SyntheticTwin(LiveFeed& feed, std::shared_ptr<const std::vector<uint8_t>> png)
      : feed_(feed), png_(std::move(png)), thread_([this] { run(); }) {}
  ~SyntheticTwin() {
    stop_ = true;
    thread_.join();
  }
  uint64_t published() const { return published_; }

 private:
  void run() {
    feed_.set_source("synthetic://web_browser_test");
    const auto t0 = std::chrono::steady_clock::now();
    for (uint64_t i = 0; !stop_; ++i) {
      feed_.publish(synthetic_sample(i, kElbowDeg, kPronationDeg, kCarryingDeg));
      published_ = i + 1;
      if (i % 50 == 0) {
        IngestCounters c;
        c.link.frames = static_cast<uint32_t>(i + 1);
        c.accepted = i + 1;
        c.bytes = 92 * (i + 1);
        feed_.set_counters(c);
        feed_.publish_image(png_, i);
      }
      std::this_thread::sleep_until(t0 + std::chrono::microseconds(2000 * (i + 1)));
    }
  }

  LiveFeed& feed_;
  std::shared_ptr<const std::vector<uint8_t>> png_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> published_{0};
  std::thread thread_;
};

struct BrowserRun {
  int exit_code = -1;
  std::string out;
};

// Chromium headless on `url` with `mode` (--dump-dom or --screenshot=...); its stderr (mostly
// D-Bus complaints in a container) goes to dir/chromium.log. `timeout` bounds a hung browser.
// Headless Chromium now and then hangs at start-up with no output (seen once in ~20 runs here,
// the zygote stops answering); a run killed by the timeout is tried once more with a fresh
// profile. Every check on what it produced stays as it is.
BrowserRun chromium(const fs::path& dir, const std::string& url, const std::string& mode) {
  constexpr int kTimedOut = 124;  // timeout(1)'s exit status
  BrowserRun r;
  for (int attempt = 0; attempt < 2; ++attempt) {
    fs::remove_all(dir / "profile");
    if (attempt > 0)
      std::ofstream(dir / "chromium.log", std::ios::app) << "\n[retry after a hang]\n";
    const std::string cmd = "timeout -k 5 90 " + chromium_binary() +
                            " --headless=new --no-sandbox --disable-gpu --disable-dev-shm-usage"
                            " --no-first-run --no-default-browser-check --disable-extensions"
                            " --hide-scrollbars --window-size=1280,900"
                            " --user-data-dir=" +
                            (dir / "profile").string() + " --virtual-time-budget=4000 " + mode +
                            " '" + url + "' 2>>" + (dir / "chromium.log").string();
    r = BrowserRun{};
    std::FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int status = pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (r.exit_code != kTimedOut) break;
  }
  return r;
}

std::string log_tail(const fs::path& dir) {
  std::ifstream in(dir / "chromium.log");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s.size() > 3000 ? s.substr(s.size() - 3000) : s;
}

// The value of attribute `name` on <body>, or "<missing>".
std::string body_attr(const std::string& dom, const std::string& name) {
  std::smatch m;
  const std::regex body_tag("<body[^>]*>");
  if (!std::regex_search(dom, m, body_tag)) return "<missing>";
  const std::string tag = m.str();
  const std::regex attr(" " + name + "=\"([^\"]*)\"");
  return std::regex_search(tag, m, attr) ? m[1].str() : "<missing>";
}

// The text of the element with id `id`, or "<missing>".
std::string text_of(const std::string& dom, const std::string& id) {
  std::smatch m;
  const std::regex r("id=\"" + id + "\"[^>]*>([^<]*)<");
  return std::regex_search(dom, m, r) ? m[1].str() : "<missing>";
}

long long to_int(const std::string& s) {
  try {
    return std::stoll(s);
  } catch (...) {
    return -1;
  }
}

class WebBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(chromium_binary()))
        << chromium_binary() << " not found: this test needs Debian's chromium package "
        << "(apt-get install chromium; .ci/install installs it), or ARMTWIN_CHROMIUM naming a "
        << "Chromium binary.";
    dir_ = test_dir();
    twin_ = std::make_unique<SyntheticTwin>(feed_, test_png());
    WebViewParams p;
    p.port = 0;
    p.title = "armtwin live (browser test)";
    view_ = std::make_unique<WebView>(feed_, p);
    view_->start();
    // A second of data before the browser comes.
    while (twin_->published() < 500) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  void TearDown() override {
    view_.reset();  // the view before the feed it reads
    twin_.reset();
    // Kept when a test failed: the DOM, the screenshot and Chromium's log are what to look at.
    if (!HasFailure() && !dir_.empty()) fs::remove_all(dir_);
  }

  LiveFeed feed_{20000};
  fs::path dir_;
  std::unique_ptr<SyntheticTwin> twin_;
  std::unique_ptr<WebView> view_;
};

TEST_F(WebBrowser, GivenALiveFeed_WhenThePageRuns_ThenItShowsTheNewPointsTheAnglesAndTheArm) {
  // GIVEN a twin publishing at 500 Hz (SetUp)
  const uint64_t before = twin_->published();
  // WHEN Chromium loads the page and lets it run for 4 s of its (virtual) time
  const BrowserRun r = chromium(dir_, view_->url(), "--dump-dom");
  const uint64_t after = twin_->published();
  // THEN it exited cleanly with a DOM
  ASSERT_EQ(r.exit_code, 0) << "chromium failed; its log:\n" << log_tail(dir_);
  const std::string& dom = r.out;
  ASSERT_NE(dom.find("<body"), std::string::npos) << "no DOM dumped; log:\n" << log_tail(dir_);
  std::ofstream(dir_ / "dom.html") << dom;
  SCOPED_TRACE("DOM in " + (dir_ / "dom.html").string());

  // and every request of the page succeeded, and it polled more than once
  EXPECT_EQ(body_attr(dom, "data-errors"), "0") << "page error: " << text_of(dom, "error");
  EXPECT_GT(to_int(body_attr(dom, "data-polls")), 1);
  EXPECT_EQ(body_attr(dom, "data-status-loaded"), "1");
  // and it holds points up to one published while it ran, more than its first request brought
  const long long points = to_int(body_attr(dom, "data-points"));
  const long long first = to_int(body_attr(dom, "data-first-index"));
  const long long initial_last = to_int(body_attr(dom, "data-initial-last-index"));
  const long long last = to_int(body_attr(dom, "data-last-index"));
  EXPECT_GT(points, 0);
  EXPECT_GE(initial_last, static_cast<long long>(before) - 1);
  EXPECT_GT(last, initial_last) << "the page never fetched points after its first request";
  EXPECT_LT(last, static_cast<long long>(after));
  EXPECT_GE(first, 0);
  // with the published angles on show
  EXPECT_EQ(text_of(dom, "elbow-value"), "37.5");
  EXPECT_EQ(text_of(dom, "pronation-value"), "12.3");  // 12.25 to one decimal, rounded up
  EXPECT_EQ(text_of(dom, "carrying-value"), "4.0");
  EXPECT_NEAR(std::stod(body_attr(dom, "data-elbow-deg")), kElbowDeg, 1e-3);
  // and the link counters and the state
  EXPECT_GT(to_int(text_of(dom, "frames")), 0);
  EXPECT_EQ(text_of(dom, "source"), "synthetic://web_browser_test");
  EXPECT_EQ(text_of(dom, "state"), "live");
  // and the arm image, decoded at its size
  EXPECT_EQ(body_attr(dom, "data-image-loaded"), "1");
  EXPECT_GE(to_int(body_attr(dom, "data-image-id")), 1);
  EXPECT_EQ(body_attr(dom, "data-image-width"), std::to_string(kImageWidth));
}

TEST_F(WebBrowser, GivenALiveFeed_WhenThePageIsScreenshot_ThenThePlotsAndTheArmAreDrawn) {
  // GIVEN a twin publishing at 500 Hz (SetUp)
  const fs::path shot = dir_ / "page.png";
  // WHEN
  const BrowserRun r = chromium(dir_, view_->url(), "--screenshot=" + shot.string());
  // THEN a full-window PNG
  ASSERT_EQ(r.exit_code, 0) << "chromium failed; its log:\n" << log_tail(dir_);
  ASSERT_TRUE(fs::exists(shot)) << "no screenshot; log:\n" << log_tail(dir_);
  EXPECT_GT(fs::file_size(shot), 10000u);
  const sim::render::Image im = sim::render::read_png(shot.string());
  EXPECT_EQ(im.width, 1280);
  EXPECT_EQ(im.height, 900);
  // with the plot lines drawn: in the plots' column (x < 900), strongly blue pixels are the
  // elbow flexion line (#2563eb) and the upper-arm roll (#7c3aed), antialiased against white;
  // and the arm image's dark bar (40, 40, 60) shown
  long line = 0, bar = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const int r = im.at(x, y)[0], g = im.at(x, y)[1], b = im.at(x, y)[2];
      if (x < 900 && b > 180 && b - r > 90 && b - g > 60) ++line;
      if (std::abs(r - 40) < 25 && std::abs(g - 40) < 25 && std::abs(b - 60) < 25) ++bar;
    }
  EXPECT_GT(line, 1000) << "no plot line drawn; see " << shot;
  EXPECT_GT(bar, 500) << "arm image not shown; see " << shot;
}

TEST(WebBrowserStale, GivenAStreamThatStopped_WhenThePageRuns_ThenItSaysForHowLongAndShowsTheCountersAndNodeStatus) {
  ASSERT_TRUE(fs::exists(chromium_binary())) << chromium_binary() << " not found";
  const fs::path dir = test_dir();
  // GIVEN a feed whose stream stopped: 500 frames, the final counters, the master reporting its
  // magnetometer absent (running 6-axis), and then nothing for 2.5 s
  LiveFeed feed(1000);
  feed.set_source("synthetic://stopped");
  for (uint64_t i = 0; i < 500; ++i) feed.publish(synthetic_sample(i, kElbowDeg));
  IngestCounters c;
  c.link.frames = 500;
  c.accepted = 500;
  c.bytes = 500 * 110;
  namespace node = firmware::node;
  c.node[0].status = node::health_mask(node::HealthBit::kMagAbsent) |
                     node::health_mask(node::HealthBit::kFallback6Axis);
  feed.set_counters(c);
  WebViewParams p;
  p.port = 0;
  WebView view(feed, p);
  view.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  // WHEN Chromium loads the page
  const BrowserRun r = chromium(dir, view.url(), "--dump-dom");
  ASSERT_EQ(r.exit_code, 0) << "chromium failed; its log:\n" << log_tail(dir);
  const std::string& dom = r.out;
  std::ofstream(dir / "dom.html") << dom;
  SCOPED_TRACE("DOM in " + (dir / "dom.html").string());
  // THEN it says for how long no data came (at least the 2.5 s waited), counting on its own
  std::smatch m;
  const std::string state = text_of(dom, "state");
  ASSERT_TRUE(std::regex_match(state, m, std::regex("no data for ([0-9]+) s"))) << state;
  EXPECT_GE(std::stoi(m[1].str()), 2);
  EXPECT_GE(to_int(body_attr(dom, "data-status-polls")), 2);
  // and the final counters, and each node's status word with its bits by name
  EXPECT_EQ(text_of(dom, "frames"), "500");
  EXPECT_EQ(text_of(dom, "delivery"), "500 / 500");
  EXPECT_NE(body_attr(dom, "data-nodes").find("forearm"), std::string::npos);
  EXPECT_NE(dom.find("mag_absent, fallback_6axis"), std::string::npos);
  EXPECT_EQ(body_attr(dom, "data-errors"), "0") << "page error: " << text_of(dom, "error");
  view.stop();
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace armtwin::experiments::twin
