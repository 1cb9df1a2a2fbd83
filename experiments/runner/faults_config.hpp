// The scenario's [[faults]]: faults injected into a node's chips, into the UART it transmits on,
// or a reset of the node, each over a window of the run (docs/scenarios.md "[[faults]]",
// docs/faults.md for what each does and what the firmware and metrics.json show). One entry:
//   [[faults]]
//   node = "forearm"       # upper_arm | forearm
//   chip = "icm20602"      # icm20602 | ak8975 | link | node
//   kind = "transient"     # by chip, below
//   start = "5 s"          # default "0 s"
//   stop = "8 s"           # default: to the end of the run
//   rate = 0.01            # transient, derr, hofl, drop, corrupt: probability per event, (0, 1]
//   id = 0x71              # wrong_id: the identity the chip reads (0..255)
// Kinds: icm20602: absent, wrong_id, transient, stop, stuck, saturate_acc, saturate_gyro;
//        ak8975: absent, wrong_id, transient, stop, stuck, derr, hofl;
//        link (the node's transmit line: the forearm's to the master, the upper arm's to the
//        host): drop, corrupt;  node: reset (at start; no stop).
#pragma once

#include "experiments/scenario/scenario.hpp"
#include "firmware/ports/host/simulated_system.hpp"

#include <string>
#include <vector>

namespace armtwin::experiments {

// One [[faults]] entry as read (for reports).
struct FaultSpec {
  int node = 0;      // sim::Node
  std::string chip;  // "icm20602", "ak8975", "link", "node"
  std::string kind;  // the kind's name
  double start_s = 0.0;
  double stop_s = 0.0;  // +inf: to the end
  double rate = 1.0;
  int id = -1;  // wrong_id only
};

// Reads [[faults]] (or a single [faults] table) of `sc` into the nodes' setups of `sys` (their
// chips' faults, link faults and reset times) and returns the entries. Errors name the file, the
// line and the key (faults[i].key). No [[faults]]: nothing changes.
std::vector<FaultSpec> load_faults(const Scenario& sc, firmware::host::SimulatedSystemParams& sys);

}  // namespace armtwin::experiments
