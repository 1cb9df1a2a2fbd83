// End to end: the simulated nodes (the host firmware build) stream through the link to the twin
// over loopback, as the ESP-01S would over Wi-Fi.
#include "experiments/runner/run_config.hpp"
#include "experiments/twin/byte_source.hpp"
#include "experiments/twin/device.hpp"
#include "experiments/twin/receive_loop.hpp"
#include "experiments/twin/recording.hpp"
#include "experiments/twin/score.hpp"
#include "experiments/twin/session.hpp"
#include "sim/truth/truth_io.hpp"
#include "tests/support/test_files.hpp"
#include "twin_test_util.hpp"

#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>
#include <utility>

namespace armtwin::experiments::twin {
namespace {

namespace fs = std::filesystem;
constexpr double kRadToDeg = 57.29577951308232;

std::string slurp(const fs::path& p) {
  return ::armtwin::test::read_test_file(p.string());
}

// Receives from `source` into a recording with the twin's own loop until the device thread is
// done and the source has been quiet for 300 ms (or it ends).
IngestCounters receive(ByteSource& source, Session& session, const std::atomic<bool>& device_done) {
  ReceiveParams params;
  params.read_timeout_ms = 20;
  params.idle_timeout_s = 0.3;
  ReceiveHooks hooks;
  hooks.idle_armed = &device_done;
  twin::receive(source, session, params, hooks);
  return session.finish();
}

struct Loopback : ::testing::Test {
  void SetUp() override {
    dir = testing::test_dir();
    sc = testing::elbow_scenario(dir);
    rc = load_run_config(sc);
  }
  // The device streaming the scenario into the sink make_sink() gives, on a thread of its own,
  // while the twin's loop receives from `source` into `session` until the device is done.
  template <typename MakeSink>
  std::pair<DeviceResult, IngestCounters> stream(ByteSource& source, Session& session,
                                                 const DeviceOptions& opt, MakeSink make_sink) {
    std::atomic<bool> done{false};
    DeviceResult dev;
    std::thread device([&] {
      auto sink = make_sink();
      dev = run_device(sc, rc, *sink, opt);
      done = true;
    });
    const IngestCounters c = receive(source, session, done);
    device.join();
    return {dev, c};
  }
  fs::path dir;
  Scenario sc;
  RunConfig rc;
};

// A pseudo-terminal's other end as the device's sink, written in uneven pieces of 37 bytes.
struct PtySink final : FrameSink {
  int fd;
  explicit PtySink(int f) : fd(f) {}
  void send(const uint8_t* d, std::size_t n) override {
    while (n > 0) {
      const ssize_t w = ::write(fd, d, std::min<std::size_t>(n, 37));
      if (w < 0) {
        std::this_thread::sleep_for(std::chrono::microseconds(100));
        continue;
      }
      d += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  std::string describe() const override { return "pty"; }
};

TEST_F(Loopback, GivenTheSimulatedDeviceOverUdp_WhenTheTwinReceives_ThenItHasTheFirmwaresAngles) {
  // GIVEN the twin listening on a free loopback UDP port
  UdpSource source(parse_endpoint("0"));
  SessionParams sp;
  sp.out_dir = (dir / "rec").string();
  sp.scenario_path = sc.path;
  sp.source = source.describe();
  Session session(sp, nullptr);
  std::vector<TwinSample> got;
  session.on_sample([&](const TwinSample& s) { got.push_back(s); });
  // WHEN the device streams the scenario at 4x real time, dropping every 50th frame
  DeviceOptions opt;
  opt.speed = 4.0;
  opt.drop_every = 50;
  opt.keep_frames = true;
  opt.out_dir = (dir / "device").string();
  const auto [dev, c] = stream(source, session, opt, [&] {
    return udp_sink(Endpoint{"127.0.0.1", source.port()});
  });

  // THEN every frame not dropped arrived, and the drops are reported as lost, no more
  ASSERT_GT(dev.frames, 1000u);  // 500 Hz for ~2.9 s after boot and calibration
  EXPECT_EQ(dev.dropped, dev.frames / 50);
  EXPECT_EQ(c.accepted, dev.frames - dev.dropped);
  // The last frame may be a dropped one, which no later sequence number reveals.
  const uint64_t trailing = dev.frames % 50 == 0 ? 1 : 0;
  EXPECT_EQ(c.link.lost, dev.dropped - trailing);
  EXPECT_EQ(c.link.crc_errors, 0u);
  EXPECT_EQ(c.rejected, 0u);
  EXPECT_EQ(c.gaps, dev.dropped - trailing);  // each drop leaves a 4 ms step in the time stamps
  // The twin's angles are the firmware's, bit for bit (same bytes through the link).
  std::size_t j = 0;
  for (const auto& f : dev.frames_made) {
    if (j < got.size() && got[j].seq == f.header.seq) {
      ASSERT_EQ(std::memcmp(&got[j].frame.joint_relative, &f.payload.joint_relative,
                            sizeof f.payload.joint_relative),
                0)
          << "seq " << f.header.seq;
      ASSERT_EQ(std::memcmp(&got[j].frame.q_WF, &f.payload.q_WF, sizeof f.payload.q_WF), 0);
      ++j;
    }
  }
  EXPECT_EQ(j, got.size());

  // AND the MuJoCo arm fitted to the frames bends its elbow as the firmware reports, within 1 deg
  const auto frames = read_frames_csv((dir / "rec" / kFramesFile).string());
  const auto mirror = sim::read_truth_csv((dir / "rec" / kMirrorFile).string());
  ASSERT_EQ(mirror.size(), (frames.size() + 4) / 5);
  double worst_deg = 0.0;
  for (std::size_t i = 0; i < mirror.size(); ++i) {
    const RecordedFrame& f = frames[5 * i];
    EXPECT_EQ(mirror[i].t_ns, std::llround(f.t_s * 1e9));
    worst_deg = std::max(worst_deg,
                         std::fabs(mirror[i].q_joint[3] - f.joint.elbow_flexion_rad) * kRadToDeg);
  }
  EXPECT_LT(worst_deg, 1.0);
  // The elbow reached the scenario's 60 deg.
  EXPECT_NEAR(mirror.back().q_joint[3] * kRadToDeg, 60.0, 2.0);

  // AND the recording scores against the device's truth like a run: the paper's ~1 deg class
  const auto j_score =
      score_recording((dir / "rec").string(), (dir / "device" / "truth.csv").string());
  EXPECT_EQ(j_score["scored_frames"].get<uint64_t>(), c.accepted);
  EXPECT_LT(j_score["worst_time_mismatch_ms"].get<double>(), 1e-6);
  for (const char* n : {"upper_arm", "forearm"})
    EXPECT_LT(j_score["nodes"][n]["after"]["total"]["rms_deg"].get<double>(), 3.0) << n;
  EXPECT_LT(j_score["joints"]["relative"]["elbow_flexion"]["rms_deg"].get<double>(), 3.0);
  EXPECT_TRUE(fs::exists(dir / "rec" / "metrics.json"));
}

TEST_F(Loopback, GivenARecording_WhenReplayed_ThenTheSameFilesComeOutByteForByte) {
  // GIVEN a recording of the device over TCP, with every 97th frame corrupted
  TcpSource source(parse_endpoint("0"), /*once=*/true);
  SessionParams sp;
  sp.out_dir = (dir / "live").string();
  sp.source = source.describe();
  Session live(sp, nullptr);
  DeviceOptions opt;
  opt.speed = 0.0;
  opt.corrupt_every = 97;
  const auto [dev, c_live] = stream(source, live, opt, [&] {
    return tcp_sink(Endpoint{"127.0.0.1", source.port()});
  });
  EXPECT_EQ(c_live.link.crc_errors, dev.corrupted);
  EXPECT_EQ(c_live.accepted, dev.frames - dev.corrupted);
  EXPECT_EQ(c_live.link.lost, dev.corrupted);  // a frame the CRC threw away is missing

  // WHEN its raw log is replayed into a second recording
  FileSource replay((dir / "live" / kRawLogFile).string(), 0.0, 921600);
  ASSERT_TRUE(replay.is_raw_log());
  SessionParams sp2 = sp;
  sp2.out_dir = (dir / "replay").string();
  Session again(sp2, nullptr);
  std::atomic<bool> ended{true};
  const IngestCounters c_replay = receive(replay, again, ended);

  // THEN
  EXPECT_EQ(c_replay.accepted, c_live.accepted);
  for (const char* f : {kRawLogFile, kFramesFile, kMirrorFile, kStatsFile})
    EXPECT_EQ(slurp(dir / "live" / f), slurp(dir / "replay" / f)) << f;
}

TEST_F(Loopback, GivenASerialLine_WhenTheDeviceWritesIntoIt_ThenTheTwinReadsEveryFrame) {
  // GIVEN a pseudo-terminal standing in for a USB-serial adapter
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialSource source(name, 921600);
  ::close(slave);  // the source has its own descriptor
  Session session(SessionParams{}, nullptr);
  // WHEN the device's frames go into the pty's other end, in uneven pieces
  DeviceOptions opt;
  opt.speed = 0.0;
  opt.keep_frames = true;
  const auto [dev, c] =
      stream(source, session, opt, [&] { return std::make_unique<PtySink>(master); });
  ::close(master);
  // THEN
  EXPECT_GT(dev.frames, 1000u);
  EXPECT_EQ(c.accepted, dev.frames);
  EXPECT_EQ(c.link.lost, 0u);
  EXPECT_EQ(c.link.garbage_bytes, 0u);
}

TEST_F(Loopback, GivenTwoListenersOnOnePort_WhenTheSecondBinds_ThenTheErrorNamesTheAddress) {
  UdpSource first(parse_endpoint("0"));
  try {
    UdpSource second(Endpoint{"127.0.0.1", first.port()});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("udp://127.0.0.1:" + std::to_string(first.port())),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace armtwin::experiments::twin
