// What a run's nodes met and did about it, for metrics.json and the printed summary: each node's
// health (the status bits it raised and its counters, over all its boots), the faults injected
// into it, the link and overflow counters of the firmware and the host port, and why the run
// failed when a node gave no output (docs/metrics.md "Health and faults", docs/faults.md).
#pragma once

#include "firmware/ports/host/simulated_system.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace armtwin::experiments {

struct NodeFaultSummary {
  // Status bits raised since power-up (over every boot), by name, and those of the status word
  // at the end; per bit: times raised, the first occurrence [s of true time, from the boot's
  // start plus its ticks], the last action.
  struct Bit {
    std::string name;
    uint64_t count = 0;
    double first_s = 0.0;
    std::string action;
  };
  std::vector<Bit> seen;
  std::vector<std::string> status_now;
  // The firmware's health counters, summed over the boots (name, value; HealthCounters' order).
  std::vector<std::pair<std::string, uint64_t>> counters;
  // Faults injected (sim/bus/faults.hpp, the host port): "chip.kind" -> times it acted, for every
  // kind the scenario configured on the node.
  std::vector<std::pair<std::string, uint64_t>> injected;
  uint32_t boots = 1;
  int64_t attitude_samples = 0;  // ticks the runner scored an estimate of this node on
  std::string power_up_status;   // the IMU's status at the last power-up
  // Overflow and link counters of the firmware and the port, summed over the boots:
  // magnetometer driver, the node's UART transmitter, its line.
  std::vector<std::pair<std::string, uint64_t>> link;
};

struct FaultSummary {
  std::array<NodeFaultSummary, 2> node;  // sim::Node
  // The master's decoder of the slave's frames, and the host's decoder (link::DecoderCounters).
  std::vector<std::pair<std::string, uint64_t>> slave_link, host_link;
  // Why the run failed: a node that never gave an attitude, a host that got no frames.
  std::vector<std::string> failures;

  bool failed() const { return !failures.empty(); }
  // Writes nodes.<node>.health, .faults_injected, .counters, the link.slave/link.host decoders
  // and "failures" into a metrics.json object.
  void add_to(nlohmann::json& j) const;
  // One line per part with a non-zero fault counter or a status bit seen ("" parts omitted).
  std::vector<std::string> summary() const;
};

// At the end of a run. `attitude_samples`: per node, the ticks the runner scored its estimate on.
FaultSummary collect_fault_summary(const firmware::host::SimulatedSystem& system,
                                 const firmware::host::SimulatedSystemParams& params,
                                 const std::array<int64_t, 2>& attitude_samples);

}  // namespace armtwin::experiments
