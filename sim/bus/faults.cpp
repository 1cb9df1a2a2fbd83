#include "sim/bus/faults.hpp"

#include <utility>

namespace armtwin::sim::bus {

const char* chip_fault_name(ChipFaultKind k) {
  switch (k) {
    case ChipFaultKind::kAbsent:
      return "absent";
    case ChipFaultKind::kWrongId:
      return "wrong_id";
    case ChipFaultKind::kTransient:
      return "transient";
    case ChipFaultKind::kStop:
      return "stop";
    case ChipFaultKind::kStuck:
      return "stuck";
    case ChipFaultKind::kDerr:
      return "derr";
    case ChipFaultKind::kHofl:
      return "hofl";
    case ChipFaultKind::kSaturateAcc:
      return "saturate_acc";
    case ChipFaultKind::kSaturateGyro:
      return "saturate_gyro";
  }
  return "?";
}

ChipFaults::ChipFaults(std::vector<ChipFault> faults, uint64_t node_seed, FaultChip chip)
    : faults_(std::move(faults)) {
  rng_.reserve(faults_.size());
  for (size_t i = 0; i < faults_.size(); ++i) rng_.emplace_back(fault_seed(node_seed, chip, i));
}

bool ChipFaults::active(ChipFaultKind k, int64_t t_ns) const {
  return find(k, t_ns) != nullptr;
}

const ChipFault* ChipFaults::find(ChipFaultKind k, int64_t t_ns) const {
  for (const ChipFault& f : faults_)
    if (f.kind == k && f.active(t_ns)) return &f;
  return nullptr;
}

bool ChipFaults::hit(ChipFaultKind k, int64_t t_ns) {
  bool any = false;
  for (size_t i = 0; i < faults_.size(); ++i) {
    const ChipFault& f = faults_[i];
    if (f.kind != k || !f.active(t_ns)) continue;
    // Every active fault draws, so one fault's stream does not depend on another's hits.
    if (rng_[i].uniform() < f.rate) any = true;
  }
  if (any) count(k);
  return any;
}

}  // namespace armtwin::sim::bus
