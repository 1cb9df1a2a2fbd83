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
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/link/decoder.hpp"
#include "firmware/node/health.hpp"
#include "firmware/ports/host/byte_buffers.hpp"
#include "firmware/ports/host/simulated_system.hpp"
#include "firmware/ports/host/synthetic_truth.hpp"
#include "firmware/record/record_format.hpp"
#include "firmware/record/replayer.hpp"
#include "firmware/tools/target_run_files.hpp"

namespace fw = armtwin::firmware;

namespace {

using armtwin::firmware::host::VecSink;
using armtwin::firmware::host::VecSource;
using armtwin::firmware::tools::read_file;
using armtwin::firmware::tools::write_bytes;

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
  const std::vector<uint32_t> c = fw::tools::read_counts(path);
  if (c.empty()) return 1;
  fw::tools::print_instruction_stats("Mahony-EKF", "NodeCore::update, ", c);
  return 0;
}

int compare(const std::string& a_path, const std::string& b_path) {
  return fw::tools::compare_outputs(a_path, b_path, fw::record::kOutputHeaderBytes,
                                    fw::record::kOutputTickBytes, "tick record",
                                    "tick,rpy_before[3],rpy_after[3],q[4]");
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
  return fw::tools::run_tool("armtwin_fw_tool", [&] {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "record" && argc >= 3) return record(argv[2], argc > 3 ? std::stod(argv[3]) : 4.0);
    if (cmd == "stats" && argc == 3) return stats(argv[2]);
    if (cmd == "compare" && argc == 4) return compare(argv[2], argv[3]);
    if (cmd == "frames" && argc == 3) return frames(argv[2]);
    std::fprintf(stderr,
                 "usage: armtwin_fw_tool record <dir> [seconds] | stats <icount.bin> | "
                 "compare <a.bin> <b.bin> | frames <link.bin>\n");
    return 2;
  });
}
