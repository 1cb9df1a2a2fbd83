#include "experiments/twin/device.hpp"

#include "firmware/link/frames.hpp"
#include "sim/io/text_io.hpp"
#include "sim/truth/truth_generator.hpp"
#include "sim/truth/truth_io.hpp"
#include "sim/world/sensed_world.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <thread>

namespace armtwin::experiments::twin {

namespace {

// Writes all of data to fd (a stream), retrying short writes.
void write_all(int fd, const uint8_t* data, std::size_t n, const std::string& what) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && errno == EAGAIN) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    if (w <= 0) throw std::runtime_error(what + ": write failed: " + std::strerror(errno));
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

// A sink on a socket to `to`, named "<scheme>://host:port"; the socket closes with it.
class SocketSink : public FrameSink {
 public:
  ~SocketSink() override {
    if (fd_ >= 0) ::close(fd_);
  }
  std::string describe() const override { return endpoint_url(scheme_, to_); }

 protected:
  SocketSink(const char* scheme, const Endpoint& to) : scheme_(scheme), to_(to) {}
  const char* scheme_;
  Endpoint to_;
  int fd_ = -1;
};

class UdpSink final : public SocketSink {
 public:
  explicit UdpSink(const Endpoint& to) : SocketSink("udp", to) {
    const sockaddr_in a = ipv4_address(to);
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0 || ::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error(describe() + ": " + std::strerror(errno));
  }
  void send(const uint8_t* data, std::size_t n) override {
    // Nobody listening yet gives ECONNREFUSED on loopback: the frame is lost, as on Wi-Fi.
    if (::send(fd_, data, n, 0) < 0 && errno != ECONNREFUSED)
      throw std::runtime_error(describe() + ": send: " + std::strerror(errno));
  }
};

class TcpSink final : public SocketSink {
 public:
  TcpSink(const Endpoint& to, double timeout_s) : SocketSink("tcp", to) {
    const sockaddr_in a = ipv4_address(to);
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
      if (fd_ >= 0 && ::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) break;
      const std::string why = std::strerror(errno);
      if (fd_ >= 0) ::close(fd_);
      fd_ = -1;
      if (std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error(describe() + ": cannot connect: " + why);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  void send(const uint8_t* data, std::size_t n) override { write_all(fd_, data, n, describe()); }
};

class SerialSink final : public FrameSink {
 public:
  SerialSink(const std::string& device, uint32_t baud) : device_(device) {
    fd_ = ::open(device.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(device + ": cannot open: " + std::strerror(errno));
    // A tty is set raw at the line's rate; a FIFO or plain file is written as it is.
    if (::isatty(fd_)) {
      try {
        set_tty_raw(fd_, baud, device);
      } catch (...) {
        ::close(fd_);
        throw;
      }
    }
  }
  ~SerialSink() override {
    if (fd_ >= 0) ::close(fd_);
  }
  void send(const uint8_t* data, std::size_t n) override { write_all(fd_, data, n, device_); }
  std::string describe() const override { return "serial:" + device_; }

 private:
  std::string device_;
  int fd_ = -1;
};

class FileSink final : public FrameSink {
 public:
  explicit FileSink(const std::string& path) : file_(path) {}
  ~FileSink() override {
    try {
      file_.commit();
    } catch (...) {
    }
  }
  void send(const uint8_t* data, std::size_t n) override {
    if (std::fwrite(data, 1, n, file_.get()) != n)
      throw std::runtime_error(file_.path() + ": write failed");
  }
  std::string describe() const override { return "file:" + file_.path(); }

 private:
  sim::io::AtomicFile file_;
};

}  // namespace

std::unique_ptr<FrameSink> udp_sink(const Endpoint& to) {
  return std::make_unique<UdpSink>(to);
}
std::unique_ptr<FrameSink> tcp_sink(const Endpoint& to, double connect_timeout_s) {
  return std::make_unique<TcpSink>(to, connect_timeout_s);
}
std::unique_ptr<FrameSink> serial_sink(const std::string& device, uint32_t baud) {
  return std::make_unique<SerialSink>(device, baud);
}
std::unique_ptr<FrameSink> file_sink(const std::string& path) {
  return std::make_unique<FileSink>(path);
}

DeviceResult run_device(const Scenario& sc, const RunConfig& rc, FrameSink& sink,
                        const DeviceOptions& opt, const std::atomic<bool>* stop) {
  namespace link = firmware::link;
  sim::TruthGenerator gen(sc.truth);
  // The chips see the worn node and the world's disturbances, as in `armtwin run`; truth.csv
  // holds the bone's truth, which the run scores against.
  sim::world::SensedWorld world(sc.wear, sc.disturbances, sc.seed);
  firmware::host::SimulatedSystem system(rc.system);
  std::optional<sim::TruthCsvWriter> truth_csv;
  if (!opt.out_dir.empty()) {
    sim::io::prepare_output_dir(opt.out_dir);
    truth_csv.emplace(opt.out_dir + "/truth.csv", gen.joint_names());
  }
  DeviceResult r;
  uint8_t buf[link::kMaxFrameBytes];
  const auto wall0 = std::chrono::steady_clock::now();
  sim::TruthSample s;
  int64_t k = 0;
  while (gen.next(s)) {
    if (stop && *stop) break;
    system.step(world.sensed(s));
    if (truth_csv && k % std::max(opt.truth_every, 1) == 0) truth_csv->write(s);
    ++k;
    for (const auto& f : system.take_host_frames()) {
      ++r.frames;
      if (opt.keep_frames) r.frames_made.push_back(f);
      if (opt.on_frame) opt.on_frame(f, s);
      if (opt.drop_every > 0 && r.frames % opt.drop_every == 0) {
        ++r.dropped;
        r.dropped_seq.push_back(f.header.seq);
        continue;
      }
      const std::size_t n = link::encode(f.header, f.payload, buf);
      if (opt.corrupt_every > 0 && r.frames % opt.corrupt_every == 0) {
        buf[link::kHeaderBytes + 5] ^= 0x10;  // a payload bit: the CRC must catch it
        ++r.corrupted;
      }
      sink.send(buf, n);
      ++r.sent;
    }
    if (opt.speed > 0) {
      const auto due =
          wall0 +
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>(static_cast<double>(s.t_ns) * 1e-9 / opt.speed));
      std::this_thread::sleep_until(due);
    }
  }
  r.duration_s = static_cast<double>(k) / sc.truth.rate_hz;
  if (truth_csv) {
    truth_csv->commit();
    sim::io::copy_file_atomically(sc.path, opt.out_dir + "/scenario.toml");
    nlohmann::json j = {
        {"scenario", sc.name},        {"seed", sc.seed},          {"sink", sink.describe()},
        {"duration_s", r.duration_s}, {"frames", r.frames},       {"sent", r.sent},
        {"dropped", r.dropped},       {"corrupted", r.corrupted}, {"dropped_seq", r.dropped_seq}};
    sim::io::write_file_atomically(opt.out_dir + "/device.json", j.dump(2) + "\n");
  }
  return r;
}

}  // namespace armtwin::experiments::twin
