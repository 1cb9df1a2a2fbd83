// Where the master node's bytes come from: a UDP port (the ESP-01S sends one datagram per host
// frame), a TCP port, a serial device, or a file (a raw log of an earlier session, replayed with
// its own receive times, or any plain capture of the byte stream). Network sources listen on
// 127.0.0.1 unless another address is asked for.
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace armtwin::experiments::twin {

enum class ReadStatus { kData, kTimeout, kEnd };

// Monotonic time since the session's start [ns]: the rx_ns every live source stamps.
class SessionClock {
 public:
  SessionClock();
  int64_t now_ns() const;

 private:
  int64_t start_ns_;
};

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Waits at most timeout_ms for bytes. kData: `out` holds them (replaced), `rx_ns` their receive
  // time. kEnd: the source has ended (file read, TCP peer gone with once = true, serial hung up).
  virtual ReadStatus read(std::vector<uint8_t>& out, int timeout_ms, int64_t& rx_ns) = 0;
  virtual std::string describe() const = 0;  // "udp://127.0.0.1:9750", "file:rec/raw.atwr" ...
};

struct Endpoint {
  std::string host = "127.0.0.1";
  int port = 0;  // 0: any free port (see port() of the source)
};
// "9750" or "HOST:9750" (HOST a dotted IPv4 address or "localhost"); throws std::invalid_argument
// naming the text.
Endpoint parse_endpoint(const std::string& text);
// The socket address of an endpoint; throws std::invalid_argument for a host that is not IPv4.
sockaddr_in ipv4_address(const Endpoint& e);
// How messages name an endpoint: "<scheme>://host:port", e.g. "udp://127.0.0.1:9750".
std::string endpoint_url(const std::string& scheme, const Endpoint& e);

class UdpSource final : public ByteSource {
 public:
  explicit UdpSource(const Endpoint& bind_to);  // throws std::runtime_error naming host:port
  ~UdpSource() override;
  ReadStatus read(std::vector<uint8_t>& out, int timeout_ms, int64_t& rx_ns) override;
  std::string describe() const override;
  int port() const { return port_; }
  const SessionClock& clock() const { return clock_; }
  // Datagrams the kernel dropped on this socket (receive buffer full) since it was opened: the
  // socket's drop counter in /proc/net/udp, read now, or else the last one SO_RXQ_OVFL gave
  // with a datagram; empty where Linux exposes neither.
  std::optional<uint64_t> kernel_drops() const;

 private:
  int fd_ = -1;
  std::string host_;
  int port_ = 0;
  bool have_ovfl_ = false;
  uint32_t ovfl_drops_ = 0;  // SO_RXQ_OVFL of the latest datagram
  SessionClock clock_;
};

struct TcpParams {
  int max_clients = 4;           // connections served at once; one more is closed at once [-]
  double idle_timeout_s = 10.0;  // a client that sends nothing for this long is dropped [s]
};

// Serves up to max_clients connections at once, polled together: each chunk is one client's
// bytes, stamped when the source took them from the kernel, and handed out in that order, so a
// client that connects and sends nothing (or stalls) never holds up another one's bytes or their
// receive times; it is dropped after idle_timeout_s. One device streams at a time: a second one
// sending at once mixes its chunks with the first one's. once = true: the source ends when a
// client that sent bytes has gone (a silent one leaving does not end it).
class TcpSource final : public ByteSource {
 public:
  TcpSource(const Endpoint& listen_on, bool once, const TcpParams& params = {});
  ~TcpSource() override;
  ReadStatus read(std::vector<uint8_t>& out, int timeout_ms, int64_t& rx_ns) override;
  std::string describe() const override;
  int port() const { return port_; }
  const SessionClock& clock() const { return clock_; }
  int connections() const { return connections_; }  // accepted in all
  int clients() const { return static_cast<int>(clients_.size()); }  // connected now
  uint64_t refused() const { return refused_; }        // closed at once: max_clients reached
  uint64_t idle_dropped() const { return idle_dropped_; }

 private:
  struct Client {
    int fd = -1;
    int64_t last_ns = 0;  // connected or last bytes [ns, session clock]
    bool sent = false;
  };
  struct Chunk {
    std::vector<uint8_t> bytes;
    int64_t rx_ns = 0;
  };
  // One poll over the listening socket and every client, waiting at most timeout_ms: takes what
  // each client has, accepts, drops the idle.
  void sweep(int timeout_ms);
  void drop(std::size_t i);

  int listen_fd_ = -1;
  std::string host_;
  int port_ = 0;
  bool once_;
  TcpParams params_;
  std::vector<Client> clients_;
  std::deque<Chunk> ready_;  // taken from the kernel, not yet handed out
  bool sender_left_ = false;
  int connections_ = 0;
  uint64_t refused_ = 0, idle_dropped_ = 0;
  SessionClock clock_;
};

// Sets an open tty raw 8N1 at `baud` (9600 ... 2000000); throws std::runtime_error naming `name`.
void set_tty_raw(int fd, uint32_t baud, const std::string& name);

// A tty (USB-serial adapter, or a pty in the tests), raw 8N1 at `baud`.
class SerialSource final : public ByteSource {
 public:
  SerialSource(const std::string& device, uint32_t baud);
  ~SerialSource() override;
  ReadStatus read(std::vector<uint8_t>& out, int timeout_ms, int64_t& rx_ns) override;
  std::string describe() const override;

 private:
  int fd_ = -1;
  std::string device_;
  uint32_t baud_;
  SessionClock clock_;
};

// A raw log replays its chunks with their recorded receive times; any other file is read as a
// plain byte stream, stamped as if it arrived at `plain_baud` (10 bits per byte). speed > 0 paces
// the replay at that multiple of real time (a chunk not yet due within timeout_ms gives kTimeout
// and comes on a later call); 0 reads as fast as possible.
class FileSource final : public ByteSource {
 public:
  FileSource(const std::string& path, double speed, uint32_t plain_baud);
  ~FileSource() override;
  ReadStatus read(std::vector<uint8_t>& out, int timeout_ms, int64_t& rx_ns) override;
  std::string describe() const override;
  bool is_raw_log() const { return raw_ != nullptr; }
  bool truncated() const;  // a raw log cut short (a killed session's .part)

 private:
  struct Raw;
  std::string path_;
  double speed_;
  uint32_t plain_baud_;
  std::unique_ptr<Raw> raw_;
  std::FILE* plain_ = nullptr;
  uint64_t plain_offset_ = 0;
  std::vector<uint8_t> pending_;  // read, not yet due (paced replay)
  int64_t pending_rx_ns_ = 0;
  bool have_pending_ = false;
  SessionClock clock_;
};

}  // namespace armtwin::experiments::twin
