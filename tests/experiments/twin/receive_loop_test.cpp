#include "experiments/twin/receive_loop.hpp"

#include "twin_test_util.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <deque>
#include <stdexcept>
#include <vector>

namespace armtwin::experiments::twin {
namespace {

using testing::host_frame;

// Hands out scripted reads in order (bytes, or an empty entry for a timeout), then kEnd.
struct ScriptedSource final : ByteSource {
  std::deque<std::vector<uint8_t>> reads;
  int calls = 0;
  ReadStatus read(std::vector<uint8_t>& out, int, int64_t& rx_ns) override {
    ++calls;
    if (reads.empty()) return ReadStatus::kEnd;
    out = reads.front();
    reads.pop_front();
    rx_ns = calls * 1'000'000;
    return out.empty() ? ReadStatus::kTimeout : ReadStatus::kData;
  }
  std::string describe() const override { return "script"; }
};

TEST(ReceiveLoop, GivenASourceThatEnds_WhenReceived_ThenEveryFrameIsInTheSessionAndTheEndIsSaid) {
  // GIVEN frames 0 and 1, a read that times out, then frame 3, then the end of the source
  ScriptedSource source;
  source.reads = {host_frame(0, 2000), host_frame(1, 4000), {}, host_frame(3, 8000)};
  Session session(SessionParams{}, nullptr);
  std::vector<uint64_t> progress;
  ReceiveParams params;
  params.progress_every_s = 0.0;  // every read
  ReceiveHooks hooks;
  hooks.on_progress = [&](const IngestCounters& c) { progress.push_back(c.accepted); };
  // WHEN
  const ReceiveEnd why = receive(source, session, params, hooks);
  const IngestCounters c = session.finish();
  // THEN
  EXPECT_EQ(why, ReceiveEnd::kSourceEnded);
  EXPECT_STREQ(describe(why), "source ended");
  EXPECT_EQ(source.calls, 5);
  EXPECT_EQ(c.accepted, 3u);
  EXPECT_EQ(c.link.lost, 1u);
  // AND progress was reported after each of the four reads before the end
  EXPECT_EQ(progress, (std::vector<uint64_t>{1, 2, 2, 3}));
}

TEST(ReceiveLoop, GivenAStopAlreadyAsked_WhenReceived_ThenTheSourceIsNotRead) {
  ScriptedSource source;
  source.reads = {host_frame(0, 2000)};
  Session session(SessionParams{}, nullptr);
  std::atomic<bool> stop{true};
  ReceiveHooks hooks;
  hooks.stop = &stop;
  EXPECT_EQ(receive(source, session, ReceiveParams{}, hooks), ReceiveEnd::kStopped);
  EXPECT_EQ(source.calls, 0);
  EXPECT_STREQ(describe(ReceiveEnd::kStopped), "interrupted");
}

TEST(ReceiveLoop, GivenTwoSourcesChosen_WhenOpened_ThenItIsAnError) {
  SourceChoice choice;
  choice.udp = std::string("0");
  choice.tcp = std::string("0");
  EXPECT_THROW(open_source(choice), std::invalid_argument);
}

TEST(ReceiveLoop, GivenAUdpAddress_WhenOpened_ThenItListensThere) {
  SourceChoice choice;
  choice.udp = "127.0.0.1:0";  // a free port, so the test does not need 9750
  const auto source = open_source(choice);
  ASSERT_NE(dynamic_cast<UdpSource*>(source.get()), nullptr);
  EXPECT_EQ(source->describe().rfind("udp://127.0.0.1:", 0), 0u) << source->describe();
}

}  // namespace
}  // namespace armtwin::experiments::twin
