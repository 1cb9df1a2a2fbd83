// The simulated device: a scenario's physics and virtual chips drive the host build of both
// nodes' firmware (firmware/ports/host SimulatedSystem), and the master's host frames go out as
// the ESP-01S would send them: one UDP datagram per frame, or the byte stream over TCP, a serial
// device or into a file. Frames can be dropped or corrupted on purpose, to test a receiver.
#pragma once

#include "experiments/runner/run_config.hpp"
#include "experiments/scenario/scenario.hpp"
#include "experiments/twin/byte_source.hpp"
#include "firmware/ports/host/simulated_system.hpp"
#include "sim/truth/truth_sample.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace armtwin::experiments::twin {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void send(const uint8_t* data, std::size_t n) = 0;  // one whole frame
  virtual std::string describe() const = 0;
};

// One datagram per frame to host:port.
std::unique_ptr<FrameSink> udp_sink(const Endpoint& to);
// Connects to host:port (retrying for up to connect_timeout_s) and writes the byte stream.
std::unique_ptr<FrameSink> tcp_sink(const Endpoint& to, double connect_timeout_s = 5.0);
// Writes the byte stream to a tty (set raw at baud) or any writable path (a FIFO, a pty).
std::unique_ptr<FrameSink> serial_sink(const std::string& device, uint32_t baud);
// Writes the byte stream into a file (through a temporary file, renamed when the sink closes).
std::unique_ptr<FrameSink> file_sink(const std::string& path);

struct DeviceOptions {
  double speed = 1.0;          // multiple of real time; 0: as fast as the machine goes
  uint32_t drop_every = 0;     // drop frames N, 2N, 3N, ... (1-based count); 0: none
  uint32_t corrupt_every = 0;  // flip one payload bit in frames N, 2N, ...; 0: none
  std::string out_dir;         // truth.csv, scenario.toml and device.json; empty: none
  int truth_every = 1;         // truth.csv keeps every n-th 1 kHz sample
  bool keep_frames = false;    // DeviceResult::frames holds every frame the firmware made
  // Called for every frame the firmware made (dropped and corrupted ones too, as made), with the
  // truth sample of the step that made it: a live view of the device shows both.
  std::function<void(const firmware::host::HostFrame&, const sim::TruthSample&)> on_frame;
};

struct DeviceResult {
  uint64_t frames = 0;  // host frames the master sent
  uint64_t sent = 0;    // passed to the sink (corrupted ones included)
  uint64_t dropped = 0;
  uint64_t corrupted = 0;
  double duration_s = 0.0;                             // simulated
  std::vector<firmware::host::HostFrame> frames_made;  // with keep_frames
  std::vector<uint16_t> dropped_seq;                   // sequence numbers of dropped frames
};

// Runs the scenario to its end (or until *stop turns true). Throws on sink errors.
DeviceResult run_device(const Scenario& sc, const RunConfig& rc, FrameSink& sink,
                        const DeviceOptions& opt, const std::atomic<bool>* stop = nullptr);

}  // namespace armtwin::experiments::twin
