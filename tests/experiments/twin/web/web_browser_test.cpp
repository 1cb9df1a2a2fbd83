// The live page in a real browser: headless Chromium, driven over the DevTools protocol
// (cdp_browser.hpp), against a WebView fed a known sequence of frames. Checked through the
// page's own state (window.armtwinState: what it received, and the pose it gave the three.js
// objects), its console, and a screenshot kept in the build tree (ARMTWIN_TEST_ARTEFACTS_DIR).
// Chromium missing is a failure, not a skip: .ci/install installs it. No timing is asserted:
// every wait is for a state, with a generous time-out.
#include "cdp_browser.hpp"
#include "experiments/twin/web/web_view.hpp"
#include "firmware/node/health.hpp"
#include "sim/render/image.hpp"
#include "web_test_util.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace armtwin::experiments::twin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using webtest::CdpBrowser;

constexpr int kWidth = 1280, kHeight = 900;
constexpr double kRadToDeg = 57.29577951308232;

// One directory per test and process under the build tree's artefacts: the screenshot, the
// page's state and Chromium's log stay there to look at.
fs::path artefacts_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(ARMTWIN_TEST_ARTEFACTS_DIR) / info->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The known sequence: frame i's node attitudes, turning about fixed, distinct axes.
Eigen::Quaterniond upper_q_WS(uint64_t i) {
  return Eigen::Quaterniond(
      Eigen::AngleAxisd(0.3 + 0.002 * static_cast<double>(i), Eigen::Vector3d(1, 2, 3).normalized()));
}
Eigen::Quaterniond fore_q_WS(uint64_t i) {
  return upper_q_WS(i) *
         Eigen::Quaterniond(Eigen::AngleAxisd(0.6 + 0.001 * static_cast<double>(i), -Eigen::Vector3d::UnitY()));
}
// The truth: the estimate off by 2 deg about the upper arm's x, 3 deg about the forearm's z.
constexpr double kUpperErrorDeg = 2.0, kForeErrorDeg = 3.0;
Eigen::Quaterniond upper_true(uint64_t i) {
  return upper_q_WS(i) * Eigen::Quaterniond(Eigen::AngleAxisd(kUpperErrorDeg / kRadToDeg, Eigen::Vector3d::UnitX()));
}
Eigen::Quaterniond fore_true(uint64_t i) {
  return fore_q_WS(i) * Eigen::Quaterniond(Eigen::AngleAxisd(kForeErrorDeg / kRadToDeg, Eigen::Vector3d::UnitZ()));
}

void put(const Eigen::Quaterniond& q, float* out) {
  out[0] = static_cast<float>(q.w());
  out[1] = static_cast<float>(q.x());
  out[2] = static_cast<float>(q.y());
  out[3] = static_cast<float>(q.z());
}
void put(const Eigen::Quaterniond& q, double* out) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

void publish_frames(LiveFeed& feed, uint64_t from, uint64_t to, bool with_truth) {
  for (uint64_t i = from; i < to; ++i) {
    TwinSample s = synthetic_sample(i, 30.0 + 0.01 * static_cast<double>(i), 10.0, 4.0);
    put(upper_q_WS(i), s.frame.q_WU);
    put(fore_q_WS(i), s.frame.q_WF);
    FrameTruth t;
    put(upper_true(i), t.q_WU);
    put(fore_true(i), t.q_WF);
    t.elbow_flexion_rad = (31.0 + 0.01 * static_cast<double>(i)) / kRadToDeg;
    feed.publish(s, with_truth ? &t : nullptr);
  }
}

Eigen::Quaterniond rpy_q(const Eigen::Vector3d& rpy) {
  return Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
}

Eigen::Quaterniond from_json(const json& wxyz) {
  return Eigen::Quaterniond(wxyz.at(0).get<double>(), wxyz.at(1).get<double>(),
                            wxyz.at(2).get<double>(), wxyz.at(3).get<double>());
}

// Rotation between an attitude from the page and one worked out here [deg].
double angle_deg(const json& page_wxyz, const Eigen::Quaterniond& q) {
  const double d = std::fabs(from_json(page_wxyz).normalized().dot(q.normalized()));
  return 2.0 * std::acos(std::min(1.0, d)) * kRadToDeg;
}

std::string log_tail(const fs::path& dir) {
  std::ifstream in(dir / "chromium.log");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s.size() > 3000 ? s.substr(s.size() - 3000) : s;
}

std::string describe(const std::vector<CdpBrowser::Message>& ms) {
  std::string out;
  for (const auto& m : ms) out += "  [" + m.level + "] " + m.text + "\n";
  return out;
}

// The mounts of the test: both tilted, so q_BS matters.
const Eigen::Vector3d kUpperMountRpy(0.1, -0.2, 0.3), kForeMountRpy(0.0, 0.15, -0.1);

WebViewParams view_params(bool with_arm) {
  WebViewParams p;
  p.port = 0;
  p.title = "armtwin live (browser test)";
  if (with_arm) {
    p.arm_urdf_path = std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf";
    p.upper_arm_mount.misalignment_rpy_rad = kUpperMountRpy;
    p.forearm_mount.misalignment_rpy_rad = kForeMountRpy;
  }
  return p;
}

// THEN-checks of the pose the page shows against frame i, worked out here: each segment's
// attitude q_WB = q_WS * q_BS^-1 from the mounts, and the elbow at the shoulder (the origin) plus
// the upper arm's 0.3255 m along its x (models/arm.urdf).
void expect_pose_of_frame(const json& pose, uint64_t i, bool with_truth) {
  SCOPED_TRACE("pose " + pose.dump());
  ASSERT_TRUE(pose.is_object());
  EXPECT_EQ(pose["index"], i);
  EXPECT_LT(angle_deg(pose["upper_q_WS"], upper_q_WS(i)), 1e-3);
  EXPECT_LT(angle_deg(pose["fore_q_WS"], fore_q_WS(i)), 1e-3);
  const Eigen::Quaterniond qU = upper_q_WS(i) * rpy_q(kUpperMountRpy).conjugate();
  const Eigen::Quaterniond qF = fore_q_WS(i) * rpy_q(kForeMountRpy).conjugate();
  EXPECT_LT(angle_deg(pose["upper_q_WB"], qU), 1e-3);
  EXPECT_LT(angle_deg(pose["fore_q_WB"], qF), 1e-3);
  const Eigen::Vector3d elbow = qU * Eigen::Vector3d(0.3255, 0, 0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pose["elbow_W_m"][k].get<double>(), elbow[k], 1e-5);
  if (!with_truth) {
    EXPECT_TRUE(pose["truth"].is_null());
    return;
  }
  ASSERT_TRUE(pose["truth"].is_object());
  EXPECT_LT(angle_deg(pose["truth"]["upper_q_WB"], upper_true(i) * rpy_q(kUpperMountRpy).conjugate()), 1e-3);
  EXPECT_LT(angle_deg(pose["truth"]["fore_q_WB"], fore_true(i) * rpy_q(kForeMountRpy).conjugate()), 1e-3);
}

class WebBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(webtest::chromium_binary()))
        << webtest::chromium_binary() << " not found: this test needs Debian's chromium package "
        << "(apt-get install chromium; .ci/install installs it), or ARMTWIN_CHROMIUM naming a "
        << "Chromium binary.";
    dir_ = artefacts_dir();
  }
  void TearDown() override {
    if (browser_) {
      std::ofstream(dir_ / "messages.txt") << describe(browser_->messages());
      try {
        std::ofstream(dir_ / "state.json") << browser_->evaluate("window.armtwinState").dump(2);
      } catch (...) {
      }
    }
    browser_.reset();  // the browser before the server it talks to
    view_.reset();
  }
  void open(const WebViewParams& p) {
    view_ = std::make_unique<WebView>(feed_, p);
    view_->start();
    browser_ = std::make_unique<CdpBrowser>(dir_, kWidth, kHeight);
    browser_->navigate(view_->url());
  }
  json state() { return browser_->evaluate("window.armtwinState"); }

  LiveFeed feed_{20000};  // outlives the view that reads it
  fs::path dir_;
  std::unique_ptr<WebView> view_;
  std::unique_ptr<CdpBrowser> browser_;
};

TEST_F(WebBrowser, GivenKnownFrames_WhenThePageRuns_ThenTheArmFollowsThemPausesScrubsAndIsDrawn) {
  // GIVEN a feed holding frames 0..499 with the truth, and a MuJoCo picture
  LiveFeed& feed = feed_;
  feed.set_source("synthetic://web_browser_test");
  publish_frames(feed, 0, 500, true);
  sim::render::Image im;
  im.width = 64;
  im.height = 48;
  im.rgb.assign(static_cast<size_t>(im.width) * im.height * 3, 120);
  feed.publish_image(std::make_shared<const std::vector<uint8_t>>(sim::render::encode_png(im)), 499);

  // WHEN Chromium opens the page
  open(view_params(true));
  ASSERT_TRUE(browser_->wait_for("window.armtwinState && armtwinState.arm.loaded && "
                                 "armtwinState.last_index === 499 && armtwinState.status_loaded"))
      << "the page never got the frames: " << describe(browser_->messages()) << log_tail(dir_);
  // THEN it built the arm from the URDF's three visuals (upper arm, forearm, hand) and holds
  // every frame, the newest shown with the truth beside it
  json s = state();
  EXPECT_EQ(s["arm"]["meshes"], 3);
  EXPECT_EQ(s["frames_received"], 500);
  EXPECT_EQ(s["first_index"], 0);
  EXPECT_EQ(s["has_truth"], true);
  EXPECT_NEAR(s["last_time_s"].get<double>(), 499 * 2e-3, 1e-9);
  EXPECT_LT(angle_deg(s["upper_q"], upper_q_WS(499)), 1e-3);
  EXPECT_LT(angle_deg(s["fore_q"], fore_q_WS(499)), 1e-3);
  expect_pose_of_frame(s["pose"], 499, true);

  // WHEN 500 more frames are published while the page is open
  publish_frames(feed, 500, 1000, true);
  ASSERT_TRUE(browser_->wait_for("armtwinState.last_index === 999 && armtwinState.pose.index === 999"))
      << state().dump();
  // THEN they were pushed to it, and the arm follows the newest
  s = state();
  EXPECT_EQ(s["frames_received"], 1000);
  EXPECT_GE(s["events"]["points"].get<int>(), 2);
  expect_pose_of_frame(s["pose"], 999, true);

  // WHEN paused and scrubbed back to the 21st frame kept in the history
  browser_->evaluate("document.getElementById('pause').click(); const r = "
                     "document.getElementById('scrub'); r.value = 20; "
                     "r.dispatchEvent(new Event('input')); true");
  s = state();
  EXPECT_EQ(s["paused"], true);
  const uint64_t k = s["pose"]["index"].get<uint64_t>();
  // THEN an earlier frame is shown, exactly as sent
  EXPECT_GT(k, 0u);
  EXPECT_LT(k, 999u);
  expect_pose_of_frame(s["pose"], k, true);
  // and it stays while more frames come
  publish_frames(feed, 1000, 1200, true);
  ASSERT_TRUE(browser_->wait_for("armtwinState.last_index === 1199")) << state().dump();
  expect_pose_of_frame(state()["pose"], k, true);
  // WHEN live again THEN the newest
  browser_->evaluate("document.getElementById('pause').click(); true");
  s = state();
  EXPECT_EQ(s["paused"], false);
  expect_pose_of_frame(s["pose"], 1199, true);

  // THEN the plots hold points, the MuJoCo picture came, and nothing went wrong in the page
  ASSERT_TRUE(browser_->wait_for("armtwinState.charts.updates > 0 && armtwinState.image_id >= 1 && "
                                 "armtwinState.charts.error_points > 0"))
      << state().dump();
  s = state();
  EXPECT_GT(s["charts"]["joint_points"].get<int>(), 0);
  EXPECT_GT(s["charts"]["health_points"].get<int>(), 0);
  EXPECT_TRUE(s["errors"].empty()) << s["errors"].dump();
  EXPECT_TRUE(browser_->errors().empty()) << describe(browser_->errors());

  // WHEN a screenshot is taken
  const std::vector<uint8_t> png = browser_->screenshot();
  const fs::path shot = dir_ / "live_view.png";
  std::ofstream(shot, std::ios::binary).write(reinterpret_cast<const char*>(png.data()),
                                              static_cast<std::streamsize>(png.size()));
  // THEN it is the window, and the 3D view in it is not blank: many colours, the estimate's
  // blue ghost and the truth's skin tone among them
  const sim::render::Image page = sim::render::read_png(shot.string());
  EXPECT_EQ(page.width, kWidth);
  EXPECT_EQ(page.height, kHeight);
  const json r = browser_->evaluate(
      "(() => { const b = document.getElementById('view').getBoundingClientRect(); "
      "return [Math.round(b.left), Math.round(b.top), Math.round(b.right), Math.round(b.bottom)]; })()");
  SCOPED_TRACE("view at " + r.dump() + ", screenshot " + shot.string());
  std::set<uint32_t> colours;
  long blue = 0, skin = 0;
  for (int y = std::max(0, r[1].get<int>()); y < std::min(page.height, r[3].get<int>()); ++y)
    for (int x = std::max(0, r[0].get<int>()); x < std::min(page.width, r[2].get<int>()); ++x) {
      const uint8_t* px = page.at(x, y);
      colours.insert(uint32_t{px[0]} << 16 | uint32_t{px[1]} << 8 | px[2]);
      if (px[2] > px[0] + 40 && px[2] > px[1] + 15) ++blue;
      if (px[0] > px[2] + 25 && px[1] > px[2] + 10 && px[0] > 120) ++skin;
    }
  EXPECT_GT(colours.size(), 200u);
  EXPECT_GT(blue, 500);
  EXPECT_GT(skin, 500);
}

TEST_F(WebBrowser, GivenAStreamThatStoppedWithoutTruthOrArm_WhenThePageRuns_ThenItSaysSoAndShowsTheNodeStatus) {
  // GIVEN 500 frames without truth, the master reporting its magnetometer absent (running
  // 6-axis), no arm model, and then nothing for 2.5 s
  LiveFeed& feed = feed_;
  feed.set_source("synthetic://stopped");
  publish_frames(feed, 0, 500, false);
  IngestCounters c;
  c.link.frames = 500;
  c.accepted = 500;
  c.bytes = 500 * 110;
  namespace node = firmware::node;
  c.node[0].status = node::health_mask(node::HealthBit::kMagAbsent) |
                     node::health_mask(node::HealthBit::kFallback6Axis);
  feed.set_counters(c);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  // WHEN
  open(view_params(false));
  ASSERT_TRUE(browser_->wait_for("window.armtwinState && armtwinState.last_index === 499 && "
                                 "armtwinState.events.status >= 2 && armtwinState.arm.available === false"))
      << describe(browser_->messages()) << log_tail(dir_);
  ASSERT_TRUE(browser_->wait_for("/no data for/.test(armtwinState.state_text || '')")) << state().dump();
  // THEN it says for how long no data came (at least the 2.5 s waited)
  json s = state();
  std::smatch m;
  const std::string text = s["state_text"];
  ASSERT_TRUE(std::regex_search(text, m, std::regex("no data for ([0-9]+) s"))) << text;
  EXPECT_GE(std::stoi(m[1].str()), 2);
  // and that this source gives no truth, with the frames' pose and no ghost
  EXPECT_EQ(s["has_truth"], false);
  EXPECT_TRUE(s["pose"]["truth"].is_null());
  EXPECT_NE(browser_->evaluate("document.getElementById('error-title').textContent")
                .get<std::string>()
                .find("no truth from this source"),
            std::string::npos);
  // and the counters, and each node's status word with its bits by name
  EXPECT_EQ(browser_->evaluate("document.getElementById('frames').textContent"), "500");
  EXPECT_EQ(browser_->evaluate("document.getElementById('delivery').textContent"), "500 / 500");
  EXPECT_NE(s["nodes"].dump().find("forearm"), std::string::npos);
  EXPECT_NE(browser_->evaluate("document.getElementById('nodes').textContent")
                .get<std::string>()
                .find("mag_absent, fallback_6axis"),
            std::string::npos);
  EXPECT_TRUE(s["errors"].empty()) << s["errors"].dump();
  EXPECT_TRUE(browser_->errors().empty()) << describe(browser_->errors());
}

TEST_F(WebBrowser, GivenHeadingAlignment_WhenTheWearerHoldsTheZeroPoseTurned_ThenTheArmIsDrawnFacingTheModelsWay) {
  // GIVEN a feed told the model's zero pose (both segments along W's axes, so each site's
  // attitude is its mount's q_BS), and a wearer holding that pose facing 40 deg from +x: the
  // first 0.4 s of frames only
  constexpr double kTurnDeg = 40.0;
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(kTurnDeg / kRadToDeg, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond zero_U = rpy_q(kUpperMountRpy), zero_F = rpy_q(kForeMountRpy);
  LiveFeed& feed = feed_;
  feed.set_source("synthetic://aligned");
  feed.align_heading({zero_U.toRotationMatrix(), zero_F.toRotationMatrix()});
  auto publish_held = [&](uint64_t from, uint64_t to) {
    for (uint64_t i = from; i < to; ++i) {
      TwinSample s = synthetic_sample(i, 0.0);
      put(turn * zero_U, s.frame.q_WU);
      put(turn * zero_F, s.frame.q_WF);
      feed.publish(s);
    }
  };
  publish_held(0, 200);
  // WHEN the page opens
  open(view_params(true));
  ASSERT_TRUE(browser_->wait_for("window.armtwinState && armtwinState.arm.loaded && "
                                 "armtwinState.last_index === 199 && armtwinState.align_heading"))
      << describe(browser_->messages()) << log_tail(dir_);
  // THEN it waits for the zero pose: the arm is drawn as received, 40 deg off the model's way
  json s = state();
  EXPECT_TRUE(s["heading_alignment_deg"].is_null());
  EXPECT_NEAR(angle_deg(s["pose"]["upper_q_WB"], Eigen::Quaterniond::Identity()), kTurnDeg, 1e-3);
  EXPECT_NE(browser_->evaluate("document.getElementById('view-note').textContent")
                .get<std::string>()
                .find("hold the zero pose"),
            std::string::npos);

  // WHEN the stream passes 0.5 s
  publish_held(200, 500);
  ASSERT_TRUE(browser_->wait_for("armtwinState.last_index === 499 && "
                                 "armtwinState.pose.heading_alignment_deg !== null"))
      << state().dump();
  // THEN the turn is -40 deg, both segments are drawn along W's axes with the elbow on +x
  // (models/arm.urdf: 0.3255 m), and the attitudes the page holds stay as received
  s = state();
  SCOPED_TRACE("pose " + s["pose"].dump());
  EXPECT_NEAR(s["heading_alignment_deg"].get<double>(), -kTurnDeg, 1e-4);
  EXPECT_EQ(s["pose"]["index"], 499);
  EXPECT_LT(angle_deg(s["pose"]["upper_q_WB"], Eigen::Quaterniond::Identity()), 1e-3);
  EXPECT_LT(angle_deg(s["pose"]["fore_q_WB"], Eigen::Quaterniond::Identity()), 1e-3);
  EXPECT_NEAR(s["pose"]["elbow_W_m"][0].get<double>(), 0.3255, 1e-5);
  EXPECT_NEAR(s["pose"]["elbow_W_m"][1].get<double>(), 0.0, 1e-5);
  EXPECT_NEAR(s["pose"]["elbow_W_m"][2].get<double>(), 0.0, 1e-5);
  EXPECT_LT(angle_deg(s["pose"]["upper_q_WS"], turn * zero_U), 1e-3);
  EXPECT_NE(browser_->evaluate("document.getElementById('view-note').textContent")
                .get<std::string>()
                .find("turned -40.0"),
            std::string::npos);
  EXPECT_TRUE(s["errors"].empty()) << s["errors"].dump();
  EXPECT_TRUE(browser_->errors().empty()) << describe(browser_->errors());
}

}  // namespace
}  // namespace armtwin::experiments::twin
