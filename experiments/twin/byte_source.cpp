#include "experiments/twin/byte_source.hpp"

#include "experiments/twin/raw_log.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace armtwin::experiments::twin {

namespace {

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string errno_text() {
  return std::strerror(errno);
}

// Closes a socket whose bind or listen failed and throws "<url>: cannot <what>: <errno's text>".
[[noreturn]] void close_and_fail(int fd, const std::string& scheme, const Endpoint& at,
                                 const char* what) {
  const std::string why = errno_text();
  ::close(fd);
  throw std::runtime_error(endpoint_url(scheme, at) + ": cannot " + what + ": " + why);
}

int bound_port(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

// Waits for fd to be readable; false on timeout.
bool wait_readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  for (;;) {
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw std::runtime_error("poll: " + errno_text());
    return r > 0;
  }
}

speed_t baud_constant(uint32_t baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    default:
      throw std::invalid_argument("serial baud rate " + std::to_string(baud) +
                                  " is not one termios offers (9600 ... 2000000)");
  }
}

}  // namespace

sockaddr_in ipv4_address(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(e.port));
  const std::string host = e.host == "localhost" ? "127.0.0.1" : e.host;
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1)
    throw std::invalid_argument("not an IPv4 address: \"" + e.host + "\"");
  return a;
}

std::string endpoint_url(const std::string& scheme, const Endpoint& e) {
  return scheme + "://" + e.host + ":" + std::to_string(e.port);
}

SessionClock::SessionClock() : start_ns_(steady_ns()) {}
int64_t SessionClock::now_ns() const {
  return steady_ns() - start_ns_;
}

Endpoint parse_endpoint(const std::string& text) {
  Endpoint e;
  std::string port = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    e.host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (e.host.empty()) throw std::invalid_argument("endpoint \"" + text + "\": empty host");
  }
  char* end = nullptr;
  errno = 0;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || errno != 0 || p < 0 || p > 65535)
    throw std::invalid_argument("endpoint \"" + text + "\": port must be 0..65535, got \"" + port +
                                "\"");
  e.port = static_cast<int>(p);
  try {
    (void)ipv4_address(e);  // the host must parse
  } catch (const std::invalid_argument& err) {
    throw std::invalid_argument("endpoint \"" + text + "\": " + err.what());
  }
  return e;
}

// ---- UDP ----
UdpSource::UdpSource(const Endpoint& bind_to) : host_(bind_to.host) {
  const sockaddr_in a = ipv4_address(bind_to);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error("udp socket: " + errno_text());
  // Room for a few seconds of frames while the receiver is busy writing.
  const int rcvbuf = 4 << 20;
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  // Each datagram then carries the socket's drop count so far.
  const int yes = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &yes, sizeof yes);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    close_and_fail(fd_, "udp", bind_to, "bind");
  port_ = bound_port(fd_);
}

UdpSource::~UdpSource() {
  if (fd_ >= 0) ::close(fd_);
}

ReadStatus UdpSource::read(std::vector<uint8_t>& out, int timeout_ms, int64_t& rx_ns) {
  if (!wait_readable(fd_, timeout_ms)) return ReadStatus::kTimeout;
  out.resize(65536);
  iovec iov{out.data(), out.size()};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, 0);
  rx_ns = clock_.now_ns();
  if (n < 0) {
    if (errno == EINTR || errno == EAGAIN) return ReadStatus::kTimeout;
    throw std::runtime_error(describe() + ": recv: " + errno_text());
  }
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c))
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&ovfl_drops_, CMSG_DATA(c), sizeof ovfl_drops_);
      have_ovfl_ = true;
    }
  out.resize(static_cast<std::size_t>(n));
  return n > 0 ? ReadStatus::kData : ReadStatus::kTimeout;
}

std::optional<uint64_t> UdpSource::kernel_drops() const {
  // /proc/net/udp: "sl local rem st tx:rx tr:when retrnsmt uid timeout inode ref pointer drops";
  // the socket is the line with its inode. It also counts drops after the last datagram read.
  struct stat st {};
  if (::fstat(fd_, &st) == 0) {
    std::ifstream in("/proc/net/udp");
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream f(line);
      std::string field[13];
      for (auto& x : field) f >> x;
      if (!f) continue;
      if (field[9] == std::to_string(st.st_ino)) {
        const uint64_t proc_drops = std::strtoull(field[12].c_str(), nullptr, 10);
        return std::max<uint64_t>(proc_drops, have_ovfl_ ? ovfl_drops_ : 0);
      }
    }
  }
  if (have_ovfl_) return ovfl_drops_;
  return std::nullopt;
}

std::string UdpSource::describe() const {
  return endpoint_url("udp", {host_, port_});
}

// ---- TCP ----
TcpSource::TcpSource(const Endpoint& listen_on, bool once, const TcpParams& params)
    : host_(listen_on.host), once_(once), params_(params) {
  if (params_.max_clients < 1)
    throw std::invalid_argument("tcp: max_clients must be at least 1, got " +
                                std::to_string(params_.max_clients));
  if (!(params_.idle_timeout_s > 0))
    throw std::invalid_argument("tcp: idle timeout must be positive, got " +
                                std::to_string(params_.idle_timeout_s) + " s");
  const sockaddr_in a = ipv4_address(listen_on);
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (listen_fd_ < 0) throw std::runtime_error("tcp socket: " + errno_text());
  const int yes = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(listen_fd_, 16) != 0)
    close_and_fail(listen_fd_, "tcp", listen_on, "listen");
  port_ = bound_port(listen_fd_);
}

TcpSource::~TcpSource() {
  for (const Client& c : clients_) ::close(c.fd);
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void TcpSource::drop(std::size_t i) {
  if (clients_[i].sent) sender_left_ = true;
  ::close(clients_[i].fd);
  clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(i));
}

void TcpSource::sweep(int timeout_ms) {
  const auto idle_ns = static_cast<int64_t>(params_.idle_timeout_s * 1e9);
  // Wake in time for the next idle deadline.
  int64_t now = clock_.now_ns();
  for (const Client& c : clients_) {
    const int64_t left_ms = (c.last_ns + idle_ns - now) / 1'000'000 + 1;
    timeout_ms = static_cast<int>(std::clamp<int64_t>(left_ms, 0, timeout_ms));
  }
  std::vector<pollfd> p;
  p.push_back({listen_fd_, POLLIN, 0});
  for (const Client& c : clients_) p.push_back({c.fd, POLLIN, 0});
  int r;
  do {
    r = ::poll(p.data(), p.size(), std::max(timeout_ms, 0));
  } while (r < 0 && errno == EINTR);
  if (r < 0) throw std::runtime_error(describe() + ": poll: " + errno_text());
  // Every client with bytes first, each stamped as it is taken; then the idle and the gone.
  std::vector<bool> gone(clients_.size(), false);
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    if (p[i + 1].revents == 0) continue;
    Chunk chunk;
    chunk.bytes.resize(65536);
    const ssize_t n = ::recv(clients_[i].fd, chunk.bytes.data(), chunk.bytes.size(), MSG_DONTWAIT);
    chunk.rx_ns = clock_.now_ns();
    if (n > 0) {
      chunk.bytes.resize(static_cast<std::size_t>(n));
      clients_[i].last_ns = chunk.rx_ns;
      clients_[i].sent = true;
      ready_.push_back(std::move(chunk));
    } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
      gone[i] = true;  // peer closed or reset
    }
  }
  now = clock_.now_ns();
  for (std::size_t i = clients_.size(); i-- > 0;) {
    if (gone[i]) {
      drop(i);
    } else if (now - clients_[i].last_ns > idle_ns) {
      ++idle_dropped_;
      drop(i);
    }
  }
  if (p[0].revents != 0) {
    for (;;) {
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
      if (fd < 0) break;  // EAGAIN: none left (or a connection reset before it was taken)
      if (static_cast<int>(clients_.size()) >= params_.max_clients) {
        ::close(fd);
        ++refused_;
        continue;
      }
      clients_.push_back({fd, clock_.now_ns(), false});
      ++connections_;
    }
  }
}

ReadStatus TcpSource::read(std::vector<uint8_t>& out, int timeout_ms, int64_t& rx_ns) {
  // A look at the sockets on every call, even with chunks waiting, so that bytes are stamped
  // when they came; the queue is bounded by taking no more while it holds a round per client.
  if (ready_.size() < 2 * static_cast<std::size_t>(params_.max_clients))
    sweep(ready_.empty() ? timeout_ms : 0);
  if (!ready_.empty()) {
    out.swap(ready_.front().bytes);
    rx_ns = ready_.front().rx_ns;
    ready_.pop_front();
    return ReadStatus::kData;
  }
  if (once_ && sender_left_) return ReadStatus::kEnd;
  return ReadStatus::kTimeout;
}

std::string TcpSource::describe() const {
  return endpoint_url("tcp", {host_, port_});
}

// ---- serial ----
void set_tty_raw(int fd, uint32_t baud, const std::string& name) {
  const speed_t speed = baud_constant(baud);
  termios t{};
  if (::tcgetattr(fd, &t) != 0)
    throw std::runtime_error(name + ": not a serial device: " + errno_text());
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd, TCSANOW, &t) != 0)
    throw std::runtime_error(name + ": cannot set " + std::to_string(baud) +
                             " baud raw: " + errno_text());
}

SerialSource::SerialSource(const std::string& device, uint32_t baud)
    : device_(device), baud_(baud) {
  (void)baud_constant(baud);  // a bad rate is an error before the device is touched
  fd_ = ::open(device.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(device + ": cannot open: " + errno_text());
  try {
    set_tty_raw(fd_, baud, device);
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

SerialSource::~SerialSource() {
  if (fd_ >= 0) ::close(fd_);
}

ReadStatus SerialSource::read(std::vector<uint8_t>& out, int timeout_ms, int64_t& rx_ns) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0 || (r < 0 && errno == EINTR)) return ReadStatus::kTimeout;
  if (r < 0) throw std::runtime_error(device_ + ": poll: " + errno_text());
  out.resize(4096);
  const ssize_t n = ::read(fd_, out.data(), out.size());
  rx_ns = clock_.now_ns();
  if (n > 0) {
    out.resize(static_cast<std::size_t>(n));
    return ReadStatus::kData;
  }
  if (n < 0 && errno == EAGAIN) return ReadStatus::kTimeout;
  return ReadStatus::kEnd;  // 0 or EIO: the other end hung up
}

std::string SerialSource::describe() const {
  return "serial:" + device_ + "@" + std::to_string(baud_);
}

// ---- file ----
struct FileSource::Raw {
  explicit Raw(const std::string& path) : reader(path) {}
  RawLogReader reader;
  RawChunk chunk;
};

FileSource::FileSource(const std::string& path, double speed, uint32_t plain_baud)
    : path_(path), speed_(speed), plain_baud_(plain_baud) {
  if (RawLogReader::is_raw_log(path)) {
    raw_ = std::make_unique<Raw>(path);
  } else {
    plain_ = std::fopen(path.c_str(), "rb");
    if (!plain_) throw std::runtime_error(path + ": cannot open: " + errno_text());
  }
}

FileSource::~FileSource() {
  if (plain_) std::fclose(plain_);
}

bool FileSource::truncated() const {
  return raw_ && raw_->reader.truncated();
}

ReadStatus FileSource::read(std::vector<uint8_t>& out, int timeout_ms, int64_t& rx_ns) {
  if (!have_pending_) {
    if (raw_) {
      if (!raw_->reader.next(raw_->chunk)) return ReadStatus::kEnd;
      pending_.swap(raw_->chunk.bytes);
      pending_rx_ns_ = raw_->chunk.rx_ns;
    } else {
      pending_.resize(4096);
      const std::size_t n = std::fread(pending_.data(), 1, pending_.size(), plain_);
      if (n == 0) return ReadStatus::kEnd;
      pending_.resize(n);
      plain_offset_ += n;
      pending_rx_ns_ = static_cast<int64_t>(plain_offset_ * 10 * 1'000'000'000ull / plain_baud_);
    }
    have_pending_ = true;
  }
  if (speed_ > 0) {
    // Paced to the recorded time; a pause longer than the timeout is waited out over several
    // calls, so the caller stays responsive (Ctrl-C, --duration) during it.
    // A tiny speed puts the due time past int64's range: it is then as good as never.
    const double due_ns = static_cast<double>(pending_rx_ns_) / speed_;
    const int64_t due =
        due_ns < 9.0e18 ? static_cast<int64_t>(due_ns) : int64_t{9'000'000'000'000'000'000};
    const int64_t wait = due - clock_.now_ns();
    const int64_t timeout_ns = int64_t{std::max(timeout_ms, 0)} * 1'000'000;
    if (wait > timeout_ns) {
      std::this_thread::sleep_for(std::chrono::nanoseconds(timeout_ns));
      return ReadStatus::kTimeout;
    }
    if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
  }
  out.swap(pending_);
  rx_ns = pending_rx_ns_;
  have_pending_ = false;
  return ReadStatus::kData;
}

std::string FileSource::describe() const {
  return "file:" + path_;
}

}  // namespace armtwin::experiments::twin
