#include "experiments/runner/faults_summary.hpp"

#include "firmware/node/health.hpp"
#include "sim/bus/faults.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>

namespace armtwin::experiments {
namespace {

namespace fn = firmware::node;
using Counters = std::vector<std::pair<std::string, uint64_t>>;

constexpr const char* kNodeNames[2] = {"upper_arm", "forearm"};
constexpr const char* kNodeWords[2] = {"upper arm", "forearm"};

// HealthCounters field by field, in its order.
struct HealthField {
  const char* name;
  uint32_t fn::HealthCounters::*field;
};
constexpr HealthField kHealthFields[] = {
    {"imu_bus_errors", &fn::HealthCounters::imu_bus_errors},
    {"imu_retries", &fn::HealthCounters::imu_retries},
    {"imu_reinit_attempts", &fn::HealthCounters::imu_reinit_attempts},
    {"imu_reinit_ok", &fn::HealthCounters::imu_reinit_ok},
    {"imu_stuck_samples", &fn::HealthCounters::imu_stuck_samples},
    {"acc_saturated_samples", &fn::HealthCounters::acc_saturated_samples},
    {"gyro_saturated_samples", &fn::HealthCounters::gyro_saturated_samples},
    {"acc_gated_samples", &fn::HealthCounters::acc_gated_samples},
    {"held_ticks", &fn::HealthCounters::held_ticks},
    {"filter_reseeds", &fn::HealthCounters::filter_reseeds},
    {"calibration_restarts", &fn::HealthCounters::calibration_restarts},
    {"mag_bus_errors", &fn::HealthCounters::mag_bus_errors},
    {"mag_timeouts", &fn::HealthCounters::mag_timeouts},
    {"mag_data_errors", &fn::HealthCounters::mag_data_errors},
    {"mag_overflows", &fn::HealthCounters::mag_overflows},
    {"mag_stuck_samples", &fn::HealthCounters::mag_stuck_samples},
    {"link_crc_errors", &fn::HealthCounters::link_crc_errors},
    {"link_timeouts", &fn::HealthCounters::link_timeouts},
    {"link_lost_frames", &fn::HealthCounters::link_lost_frames},
    {"slave_resets", &fn::HealthCounters::slave_resets},
    {"nonfinite_trips", &fn::HealthCounters::nonfinite_trips},
};
// Every counter but `boots` (counted from the boot summaries): a counter added to HealthCounters
// without its line here fails the build.
static_assert(sizeof(fn::HealthCounters) == (std::size(kHealthFields) + 1) * sizeof(uint32_t),
              "kHealthFields must list every HealthCounters field but boots");

Counters decoder_counters(const firmware::link::DecoderCounters& c) {
  return {{"frames", c.frames},
          {"garbage_bytes", c.garbage_bytes},
          {"bad_header", c.bad_header},
          {"crc_errors", c.crc_errors},
          {"truncated", c.truncated},
          {"lost", c.lost},
          {"out_of_order", c.out_of_order}};
}

void add(Counters& sum, const Counters& c) {
  if (sum.empty()) {
    sum = c;
    return;
  }
  for (size_t i = 0; i < c.size(); ++i) sum[i].second += c[i].second;
}

nlohmann::json to_object(const Counters& c) {
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [k, v] : c) o[k] = v;
  return o;
}

// "a 1, b 2" of the non-zero entries; `skip` names left out.
std::string nonzero(const Counters& c, const std::vector<std::string>& skip = {}) {
  std::string s;
  for (const auto& [k, v] : c) {
    if (v == 0 || std::find(skip.begin(), skip.end(), k) != skip.end()) continue;
    s += (s.empty() ? "" : ", ") + k + " " + std::to_string(v);
  }
  return s;
}

NodeFaultSummary node_summary(const firmware::host::SimulatedSystem& sys,
                            const firmware::host::NodeSetup& setup, int n) {
  const auto node = static_cast<sim::Node>(n);
  const std::vector<firmware::host::BootSummary> boots = sys.boots(node);
  const double tick_s = setup.firmware.tick_us * 1e-6;
  NodeFaultSummary r;
  r.boots = static_cast<uint32_t>(boots.size());
  r.power_up_status = firmware::drivers::to_string(sys.power_up_status(node));

  for (int b = 0; b < fn::kHealthBitCount; ++b) {
    NodeFaultSummary::Bit bit;
    bit.name = fn::health_bit_name(b);
    bool seen = false;
    for (const auto& boot : boots) {
      const fn::BitHistory& rec = boot.health.record(static_cast<fn::HealthBit>(b));
      if (!rec.seen) continue;
      if (!seen) bit.first_s = boot.start_true_ns * 1e-9 + rec.first_tick * tick_s;
      seen = true;
      bit.count += rec.count;
      bit.action = fn::health_action_name(rec.action);
    }
    if (seen) r.seen.push_back(bit);
  }
  const uint32_t word = sys.core(node).status_word();
  for (int b = 0; b < fn::kHealthBitCount; ++b)
    if (word & (1u << b)) r.status_now.emplace_back(fn::health_bit_name(b));

  for (const HealthField& f : kHealthFields) {
    uint64_t v = 0;
    for (const auto& boot : boots) v += boot.health.counters().*f.field;
    r.counters.emplace_back(f.name, v);
  }

  // Each configured kind once, in the order of the scenario's entries.
  auto put = [&](const std::string& key, uint64_t v) {
    for (const auto& [k, old] : r.injected)
      if (k == key) return;
    r.injected.emplace_back(key, v);
  };
  for (const auto& f : setup.imu_faults)
    put(std::string("icm20602.") + sim::bus::chip_fault_name(f.kind),
        sys.imu_chip(node)->faults().injected(f.kind));
  for (const auto& f : setup.mag_faults)
    put(std::string("ak8975.") + sim::bus::chip_fault_name(f.kind),
        sys.mag_chip(node)->faults().injected(f.kind));
  const firmware::host::SerialLine& line = sys.tx_line(node);
  for (const auto& f : setup.link_faults) {
    if (f.kind == firmware::host::LinkFault::Kind::kDrop)
      put("link.drop", line.bytes_dropped());
    else
      put("link.corrupt", line.bytes_corrupted());
  }
  if (!setup.reset_at_ns.empty()) put("node.reset", sys.resets(node));

  Counters mag, uart;
  for (const auto& boot : boots) {
    add(mag, {{"mag_samples", boot.mag.samples},
              {"mag_overflows", boot.mag.overflows},
              {"mag_read_errors", boot.mag.read_errors},
              {"mag_timeouts", boot.mag.timeouts},
              {"mag_bus_errors", boot.mag.bus_errors}});
    add(uart, {{"uart_frames_sent", boot.link.frames_sent}});
  }
  r.link = mag;
  r.link.insert(r.link.end(), uart.begin(), uart.end());
  r.link.emplace_back("uart_bytes_delivered", line.bytes_delivered());
  r.link.emplace_back("uart_bytes_refused", line.bytes_refused());  // the transmit FIFO was full
  return r;
}

}  // namespace

FaultSummary collect_fault_summary(const firmware::host::SimulatedSystem& system,
                                 const firmware::host::SimulatedSystemParams& params,
                                 const std::array<int64_t, 2>& attitude_samples) {
  FaultSummary rep;
  for (int n = 0; n < 2; ++n) {
    rep.node[n] = node_summary(system, params.node[n], n);
    rep.node[n].attitude_samples = attitude_samples[n];
  }
  for (const auto& boot : system.boots(sim::Node::kUpperArm))
    add(rep.slave_link, decoder_counters(boot.slave_link));
  rep.host_link = decoder_counters(system.host_link());

  for (int n = 0; n < 2; ++n) {
    const NodeFaultSummary& r = rep.node[n];
    if (r.attitude_samples > 0) continue;
    std::string why = std::string("the ") + kNodeWords[n] +
                      " node never produced an attitude (IMU " + r.power_up_status;
    std::string bits;
    for (const auto& b : r.seen) bits += (bits.empty() ? "" : ", ") + b.name;
    if (!bits.empty()) why += "; status seen: " + bits;
    rep.failures.push_back(why + ")");
  }
  if (system.host_link().frames == 0)
    rep.failures.emplace_back("the host received no frames from the upper arm node (master)");
  return rep;
}

void FaultSummary::add_to(nlohmann::json& j) const {
  for (int n = 0; n < 2; ++n) {
    const NodeFaultSummary& r = node[n];
    auto& o = j["nodes"][kNodeNames[n]];
    nlohmann::json h;
    h["boots"] = r.boots;
    h["attitude_samples"] = r.attitude_samples;
    h["power_up_status"] = r.power_up_status;
    h["status_seen"] = nlohmann::json::array();
    h["bits"] = nlohmann::json::object();
    for (const auto& b : r.seen) {
      h["status_seen"].push_back(b.name);
      h["bits"][b.name] = {{"count", b.count}, {"first_s", b.first_s}, {"action", b.action}};
    }
    h["status_now"] = r.status_now;
    h["counters"] = to_object(r.counters);
    o["health"] = h;
    o["faults_injected"] = to_object(r.injected);
    o["counters"] = to_object(r.link);
  }
  j["link"]["slave"] = to_object(slave_link);
  j["link"]["host"] = to_object(host_link);
  j["failures"] = failures;
}

std::vector<std::string> FaultSummary::summary() const {
  std::vector<std::string> out;
  for (int n = 0; n < 2; ++n) {
    const NodeFaultSummary& r = node[n];
    const std::string who = std::string(kNodeNames[n]) + ": ";
    if (const std::string s = nonzero(r.injected); !s.empty()) out.push_back(who + "injected " + s);
    // no_attitude is left out: a node that never gave an attitude is a failure of its own.
    std::string bits;
    for (const auto& b : r.seen)
      if (b.name != "no_attitude") bits += (bits.empty() ? "" : ", ") + b.name;
    if (!bits.empty()) out.push_back(who + "status seen " + bits);
    if (const std::string s = nonzero(r.counters); !s.empty()) out.push_back(who + "health " + s);
    // The counters every healthy run has are left out of the summary.
    if (const std::string s =
            nonzero(r.link, {"mag_samples", "uart_frames_sent", "uart_bytes_delivered"});
        !s.empty())
      out.push_back(who + "counters " + s);
  }
  if (const std::string s = nonzero(slave_link, {"frames"}); !s.empty())
    out.push_back("slave link (at the master): " + s);
  if (const std::string s = nonzero(host_link, {"frames"}); !s.empty())
    out.push_back("host link: " + s);
  return out;
}

}  // namespace armtwin::experiments
