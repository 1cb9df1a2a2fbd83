// The network sources against real sockets on loopback: TCP clients that stall or crowd the
// port, and what a UDP burst's sequence numbers and the kernel's drop counter tell of its losses.
#include "experiments/twin/byte_source.hpp"
#include "experiments/twin/live_feed.hpp"
#include "experiments/twin/session.hpp"
#include "twin_test_util.hpp"

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <vector>

namespace armtwin::experiments::twin {
namespace {

using testing::host_frame;

int connect_tcp(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << std::strerror(errno);
  return fd;
}

// True once the peer has closed `fd` (a read gives 0 or a reset); waits at most timeout_ms.
bool closed_by_peer(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return false;
  char c;
  const ssize_t n = ::recv(fd, &c, 1, MSG_DONTWAIT);
  return n == 0 || (n < 0 && errno == ECONNRESET);
}

// Reads from the source for at most `calls` polls of 10 ms, or until done() holds.
template <typename Done>
void pump(TcpSource& source, int calls, Done done, std::vector<uint8_t>* got = nullptr,
          std::vector<int64_t>* rx = nullptr) {
  std::vector<uint8_t> buf;
  for (int i = 0; i < calls && !done(); ++i) {
    int64_t rx_ns = 0;
    if (source.read(buf, 10, rx_ns) == ReadStatus::kData) {
      if (got) got->insert(got->end(), buf.begin(), buf.end());
      if (rx) rx->push_back(rx_ns);
    }
  }
}

TEST(TcpSource, GivenASilentClientFirst_WhenASecondStreams_ThenItsBytesAreStampedOnArrivalAndTheSilentOneIsDropped) {
  // GIVEN a source dropping clients idle for 1.5 s, and a client that connects and never sends
  TcpParams params;
  params.idle_timeout_s = 1.5;
  TcpSource source(parse_endpoint("0"), /*once=*/false, params);
  const int64_t silent_connect_ns = source.clock().now_ns();
  const int silent = connect_tcp(source.port());
  pump(source, 100, [&] { return source.clients() == 1; });
  ASSERT_EQ(source.clients(), 1);

  // WHEN a second client sends 20 frames, each one after the source has passed on the previous
  const int device = connect_tcp(source.port());
  std::vector<uint8_t> sent, got;
  std::vector<int64_t> sent_ns, done_ns;
  for (uint16_t i = 0; i < 20; ++i) {
    const auto f = host_frame(i, 2000u * i);
    sent.insert(sent.end(), f.begin(), f.end());
    sent_ns.push_back(source.clock().now_ns());
    ASSERT_EQ(::send(device, f.data(), f.size(), 0), static_cast<ssize_t>(f.size()));
    std::vector<int64_t> rx;
    pump(source, 100, [&] { return got.size() == sent.size(); }, &got, &rx);
    ASSERT_EQ(got.size(), sent.size()) << "frame " << i << " never came";
    done_ns.push_back(rx.back());
  }
  // THEN every byte came, in order, each frame stamped after it was sent and before the next
  // one was: its time of arrival, not of the silent client's leaving
  EXPECT_EQ(got, sent);
  for (std::size_t i = 0; i < sent_ns.size(); ++i) {
    EXPECT_GE(done_ns[i], sent_ns[i]) << i;
    if (i + 1 < sent_ns.size()) {
      EXPECT_LT(done_ns[i], sent_ns[i + 1]) << i;
    }
  }
  EXPECT_EQ(source.idle_dropped(), 0u);  // all this while the silent client was still there
  EXPECT_EQ(source.clients(), 2);

  // AND WHEN the device goes on sending every 100 ms
  int64_t dropped_ns = -1;
  for (uint16_t i = 20; i < 60 && dropped_ns < 0; ++i) {
    const auto f = host_frame(i, 2000u * i);
    ASSERT_EQ(::send(device, f.data(), f.size(), 0), static_cast<ssize_t>(f.size()));
    pump(source, 10, [] { return false; });
    if (source.idle_dropped() == 1) dropped_ns = source.clock().now_ns();
  }
  // THEN the silent client was closed, no sooner than its idle timeout, and the device kept
  ASSERT_GE(dropped_ns, 0) << "the silent client was never dropped";
  EXPECT_GE(dropped_ns - silent_connect_ns, 1'500'000'000);
  EXPECT_TRUE(closed_by_peer(silent, 1000));
  EXPECT_EQ(source.clients(), 1);
  EXPECT_FALSE(closed_by_peer(device, 0));
  ::close(silent);
  ::close(device);
}

TEST(TcpSource, GivenMaxClientsConnected_WhenOneMoreConnects_ThenItIsClosedAndTheOthersKept) {
  // GIVEN a source taking 2 clients, both connected
  TcpParams params;
  params.max_clients = 2;
  TcpSource source(parse_endpoint("0"), /*once=*/false, params);
  const int a = connect_tcp(source.port()), b = connect_tcp(source.port());
  pump(source, 100, [&] { return source.clients() == 2; });
  // WHEN a third connects
  const int c = connect_tcp(source.port());
  pump(source, 100, [&] { return source.refused() == 1; });
  // THEN it is closed at once and counted; the two are still served
  EXPECT_EQ(source.refused(), 1u);
  EXPECT_TRUE(closed_by_peer(c, 1000));
  EXPECT_EQ(source.clients(), 2);
  const auto f = host_frame(1, 2000);
  ASSERT_EQ(::send(b, f.data(), f.size(), 0), static_cast<ssize_t>(f.size()));
  std::vector<uint8_t> got;
  pump(source, 100, [&] { return got.size() == f.size(); }, &got);
  EXPECT_EQ(got, f);
  for (int fd : {a, b, c}) ::close(fd);
}

TEST(TcpSource, GivenOnce_WhenASilentClientLeavesThenTheSenderDoes_ThenOnlyTheSenderEndsIt) {
  // GIVEN a source that ends with its client, a silent client and a sending one
  TcpSource source(parse_endpoint("0"), /*once=*/true);
  const int silent = connect_tcp(source.port());
  const int device = connect_tcp(source.port());
  pump(source, 100, [&] { return source.clients() == 2; });
  const auto f = host_frame(0, 0);
  ASSERT_EQ(::send(device, f.data(), f.size(), 0), static_cast<ssize_t>(f.size()));
  std::vector<uint8_t> got;
  pump(source, 100, [&] { return got.size() == f.size(); }, &got);
  // WHEN the silent one leaves
  ::close(silent);
  pump(source, 100, [&] { return source.clients() == 1; });
  std::vector<uint8_t> buf;
  int64_t rx = 0;
  // THEN the source goes on
  EXPECT_EQ(source.read(buf, 10, rx), ReadStatus::kTimeout);
  // WHEN the sender leaves THEN it ends
  ::close(device);
  ReadStatus st = ReadStatus::kTimeout;
  for (int i = 0; i < 100 && st != ReadStatus::kEnd; ++i) st = source.read(buf, 10, rx);
  EXPECT_EQ(st, ReadStatus::kEnd);
}

// A UDP sender on loopback: one datagram per frame, as the ESP-01S sends them.
struct UdpSender {
  explicit UdpSender(int port) {
    fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  }
  ~UdpSender() { ::close(fd); }
  void send(const std::vector<uint8_t>& f) const { (void)::send(fd, f.data(), f.size(), 0); }
  int fd = -1;
};

// Reads datagrams into the session until `n` frames were accepted or none came for 300 ms.
void receive(UdpSource& source, Session& session, uint64_t n) {
  std::vector<uint8_t> buf;
  int64_t rx = 0;
  for (int quiet = 0; session.counters().accepted < n && quiet < 30;) {
    if (source.read(buf, 10, rx) == ReadStatus::kData) {
      session.on_bytes(buf.data(), buf.size(), rx);
      quiet = 0;
    } else {
      ++quiet;
    }
  }
}

// The twin's session on a UDP port of its own (its feed counting the delivery), and a device
// sending to that port.
class UdpDelivery : public ::testing::Test {
 protected:
  static SessionParams params_for(const UdpSource& source) {
    SessionParams sp;
    sp.source = source.describe();
    return sp;
  }
  UdpSource source{parse_endpoint("0")};
  LiveFeed feed;
  Session session{params_for(source), &feed};
  UdpSender device{source.port()};
};

TEST_F(
    UdpDelivery,
    GivenABurstWithFramesMissingAtItsStartMiddleAndEnd_WhenReceived_ThenEachIsCountedWhereItWas) {
  // GIVEN the twin on a UDP port, and a device burst of frames 0..199 (one per 2 ms, from 1.5 s
  // of device time) of which 0..6, 100..109 and 190..199 never reach the host
  const std::set<int> skipped = [] {
    std::set<int> s;
    for (int k = 0; k < 200; ++k)
      if (k < 7 || (k >= 100 && k < 110) || k >= 190) s.insert(k);
    return s;
  }();
  // WHEN the rest is sent and received
  uint64_t sent = 0;
  for (int k = 0; k < 200; ++k) {
    if (skipped.count(k)) continue;
    device.send(host_frame(static_cast<uint16_t>(k), 1'500'000u + 2000u * k));
    ++sent;
  }
  receive(source, session, sent);
  feed.set_kernel_drops(source.kernel_drops());
  // THEN the sequence numbers show the 7 before the first and the 10 inside; of the 10 after the
  // last they show nothing, and the decoder's lost counter sees only the ones inside
  const DeliveryCounts d = feed.status().delivery;
  EXPECT_EQ(d.received, 173u);
  EXPECT_EQ(d.first_seq, 7u);
  EXPECT_EQ(d.last_seq, 189u);
  EXPECT_EQ(d.missing_before_first, 7u);
  EXPECT_TRUE(d.before_first_exact);  // 1.514 s of device clock: room for 757 frames, not 65,543
  EXPECT_EQ(d.missing_inside, 10u);
  EXPECT_FALSE(d.missing_after_last.has_value());
  EXPECT_EQ(d.expected(), 190u);
  EXPECT_EQ(d.missing(), 17u);
  EXPECT_EQ(session.counters().link.lost, 10u);
  ASSERT_TRUE(d.kernel_drops.has_value()) << "Linux exposes the socket's drops";
  EXPECT_EQ(*d.kernel_drops, 0u);
  // WHEN the number of frames the device sent is known THEN the 10 after the last are counted too
  feed.set_expected_frames(200);
  const DeliveryCounts e = feed.status().delivery;
  ASSERT_TRUE(e.missing_after_last.has_value());
  EXPECT_EQ(*e.missing_after_last, 10u);
  EXPECT_EQ(e.expected(), 200u);
  EXPECT_EQ(e.missing(), 27u);
}

TEST_F(UdpDelivery,
       GivenABurstThatOverflowsTheSocket_WhenRead_ThenTheKernelsDropsAreTheDatagramsNotReceived) {
  // GIVEN a UDP source nobody reads while a device sends 20,000 frames at once: far more than
  // its receive buffer holds, so the kernel drops the tail of the burst
  constexpr int kSent = 20000;
  for (int k = 0; k < kSent; ++k) device.send(host_frame(static_cast<uint16_t>(k), 2000u * k));
  // WHEN everything queued is read
  receive(source, session, kSent);
  feed.set_kernel_drops(source.kernel_drops());
  feed.set_expected_frames(kSent);
  // THEN the frames received and the kernel's drops add up to those sent; the sequence numbers
  // saw no hole (the drops were the burst's end), only the count of frames sent reveals them
  const DeliveryCounts d = feed.status().delivery;
  ASSERT_TRUE(d.kernel_drops.has_value());
  EXPECT_GT(*d.kernel_drops, 0u);
  EXPECT_EQ(d.received + *d.kernel_drops, static_cast<uint64_t>(kSent));
  EXPECT_EQ(session.counters().link.lost, 0u);
  EXPECT_EQ(d.missing_inside, 0u);
  ASSERT_TRUE(d.missing_after_last.has_value());
  EXPECT_EQ(*d.missing_after_last, *d.kernel_drops);
}

TEST(DeliveryTally, GivenSequencesThatWrap_WhenTallied_ThenTheDeviceClockCountsTheWholeWraps) {
  // GIVEN frames 65530..65535, 0..5 (the 16-bit sequence wraps, nothing missing), then an outage
  // of exactly 70,000 frame periods (140 s: more than one whole wrap) with frame 5 + 70,000
  DeliveryTally t;
  int64_t t_us = 300'000'000;  // 300 s after power-up: room for 150,000 frames before the first
  uint64_t n = 0;
  for (int k = 0; k < 12; ++k, t_us += 2000, ++n) t.add(static_cast<uint16_t>(65530 + k), t_us);
  const DeliveryCounts a = t.counts();
  EXPECT_EQ(a.received, 12u);
  EXPECT_EQ(a.last_seq, 65530u + 11u);
  EXPECT_EQ(a.missing_inside, 0u);
  EXPECT_FALSE(a.before_first_exact);  // 65,530 or 131,066 frames before it: both fit
  // WHEN the outage passes
  const int64_t gap_us = 70'000 * 2000;
  t.add(static_cast<uint16_t>((65530 + 11 + 70'000) % 65536), t_us - 2000 + gap_us);
  // a repeat of that frame is not counted twice
  t.add(static_cast<uint16_t>((65530 + 11 + 70'000) % 65536), t_us - 2000 + gap_us);
  // THEN
  const DeliveryCounts b = t.counts();
  EXPECT_EQ(b.received, 13u);
  EXPECT_EQ(b.last_seq, 65530u + 11u + 70'000u);
  EXPECT_EQ(b.missing_inside, 69'999u);
  EXPECT_EQ(b.out_of_order, 1u);
}

}  // namespace
}  // namespace armtwin::experiments::twin
