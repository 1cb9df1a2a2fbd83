// armtwin_fw_tool: host side of the firmware-in-the-loop runs (docs/firmware.md).
//   armtwin_fw_tool record <dir> [seconds]
//       runs the two-node SimulatedSystem on a synthetic forearm motion with the firmware's
//       default parameters, writes <dir>/replay_in.atrc (the forearm node's raw bus bytes) and
//       <dir>/host_out.bin (the host build replaying that record, replayer.hpp format).
//   armtwin_fw_tool stats <replay_icount.bin>
//       prints the instructions per Mahony-EKF update counted on the target.
//   armtwin_fw_tool compare <a.bin> <b.bin>
//       compares two replay outputs; on a difference prints the first differing tick and field.
//   armtwin_fw_tool frames <link.bin>
//       decodes the frames a node sent on a UART (captured bytes) and prints their count, how
//       many carried an attitude, and the health bits their status words held.
#include <algorithm>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>
#include "sim/io/text_io.hpp"

#include "firmware/ports/host/byte_buffers.hpp"
#include "firmware/ports/host/simulated_system.hpp"
#include "firmware/ports/host/synthetic_truth.hpp"
#include "firmware/record/record_format.hpp"
#include "firmware/link/decoder.hpp"
#include "firmware/node/health.hpp"
#include "firmware/record/replayer.hpp"

namespace fw = armtwin::firmware;

namespace {

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open");
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& data) {
  armtwin::sim::io::write_file_atomically(
      path, std::string_view(reinterpret_cast<const char*>(data.data()), data.size()));
}

using armtwin::firmware::host::VecSink;
using armtwin::firmware::host::VecSource;

int record(const std::string& dir, double seconds) {
  fw::host::SimulatedSystemParams p;
  p.seed = 4;
  p.record = true;
  fw::host::SimulatedSystem sys(p);
  // Forearm: at rest for the calibration, then a swing about a tilted axis that moves all three
  // angles, then a faster one; upper arm at rest.
  fw::host::SyntheticNodeMotion up, fore;
  fore.axis_W = Eigen::Vector3d(0.48, 0.6, 0.64).normalized();
  fore.amplitude_rad = 60.0 * M_PI / 180.0;
  fore.frequency_hz = 0.7;
  fore.t_start_s = 1.3;
  const auto n = static_cast<int64_t>(std::llround(seconds * 1000.0));
  for (int64_t k = 0; k < n; ++k) sys.step(fw::host::synthetic_sample(up, fore, k));
  const std::vector<uint8_t> rec = sys.record(armtwin::sim::Node::kForearm);
  write_bytes(dir + "/replay_in.atrc", rec);
  VecSource src(rec);
  VecSink out;
  const auto err = fw::record::run_replay(src, out, nullptr, fw::node::NodeParams{}, nullptr);
  write_bytes(dir + "/host_out.bin", out.v);
  std::printf("record: %lld ticks, %zu record bytes, %zu output bytes, replay %s\n",
              static_cast<long long>(n), rec.size(), out.v.size(),
              err == fw::record::ReplayError::kOk ? "ok" : "FAILED");
  return err == fw::record::ReplayError::kOk ? 0 : 1;
}

int stats(const std::string& path) {
  const std::vector<uint8_t> d = read_file(path);
  std::vector<uint32_t> c(d.size() / 4);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = fw::record::get_u32(&d[4 * i]);
  if (c.empty()) {
    std::fprintf(stderr, "%s: no instruction counts\n", path.c_str());
    return 1;
  }
  std::vector<uint32_t> s = c;
  std::sort(s.begin(), s.end());
  double sum = 0;
  for (uint32_t v : c) sum += v;
  std::printf(
      "instructions per Mahony-EKF update (NodeCore::update, %zu updates): min %u, "
      "median %u, mean %.0f, p99 %u, max %u\n",
      s.size(), s.front(), s[s.size() / 2], sum / static_cast<double>(s.size()),
      s[s.size() * 99 / 100], s.back());
  return 0;
}

int compare(const std::string& a_path, const std::string& b_path) {
  const std::vector<uint8_t> a = read_file(a_path);
  const std::vector<uint8_t> b = read_file(b_path);
  if (a == b) {
    std::printf("compare: %zu bytes, bit-identical\n", a.size());
    return 0;
  }
  const std::size_t n = std::min(a.size(), b.size());
  std::size_t i = 0;
  while (i < n && a[i] == b[i]) ++i;
  std::printf("compare: sizes %zu and %zu, first difference at byte %zu", a.size(), b.size(), i);
  if (i >= fw::record::kOutputHeaderBytes) {
    const std::size_t rec = (i - fw::record::kOutputHeaderBytes) / fw::record::kOutputTickBytes;
    const std::size_t field =
        ((i - fw::record::kOutputHeaderBytes) % fw::record::kOutputTickBytes) / 4;
    std::printf(" (tick record %zu, field %zu of tick,rpy_before[3],rpy_after[3],q[4])", rec, field);
  }
  std::printf("\n");
  return 1;
}

int frames(const std::string& path) {
  struct Seen {
    uint32_t euler = 0, sync = 0, host = 0, with_attitude = 0, status = 0;
  } seen;
  fw::link::Decoder dec(
      [](const fw::link::DecodedFrame& f, void* user) {
        auto& s = *static_cast<Seen*>(user);
        if (f.header.type == fw::link::FrameType::kSlaveEuler) {
          fw::link::SlaveEulerPayload p;
          fw::link::parse(f.payload, p);
          ++s.euler;
          if (!(p.flags & fw::link::kFlagAttitudeInvalid)) ++s.with_attitude;
          s.status |= p.status;
        } else if (f.header.type == fw::link::FrameType::kHostJoint) {
          fw::link::HostJointPayload p;
          fw::link::parse(f.payload, p);
          ++s.host;
          if (!(p.flags & fw::link::kFlagAttitudeInvalid)) ++s.with_attitude;
          s.status |= p.status_U;
        } else {
          ++s.sync;
        }
      },
      &seen);
  const std::vector<uint8_t> d = read_file(path);
  dec.push(d.data(), d.size());
  dec.finish();
  std::printf("frames: %zu bytes, %u Euler, %u sync, %u host, %u with an attitude, "
              "%u CRC errors; status:",
              d.size(), seen.euler, seen.sync, seen.host, seen.with_attitude,
              dec.counters().crc_errors);
  for (int b = 0; b < fw::node::kHealthBitCount; ++b)
    if (seen.status & (1u << b)) std::printf(" %s", fw::node::health_bit_name(b));
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "record" && argc >= 3) return record(argv[2], argc > 3 ? std::stod(argv[3]) : 4.0);
    if (cmd == "stats" && argc == 3) return stats(argv[2]);
    if (cmd == "compare" && argc == 4) return compare(argv[2], argv[3]);
    if (cmd == "frames" && argc == 3) return frames(argv[2]);
    std::fprintf(stderr,
                 "usage: armtwin_fw_tool record <dir> [seconds] | stats <icount.bin> | "
                 "compare <a.bin> <b.bin> | frames <link.bin>\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armtwin_fw_tool: %s\n", e.what());
    return 1;
  }
}
