#include "sim/world/sensed_world.hpp"

#include <cmath>

namespace armtwin::sim::world {

SensedWorld::SensedWorld(const std::optional<WearParams>& wear,
                         const DisturbanceParams& disturbances, uint64_t seed) {
  if (wear) wear_.emplace(*wear, seed);
  if (disturbances.any()) world_.emplace(disturbances, seed);
}

const TruthSample& SensedWorld::sensed(const TruthSample& bone) {
  if (!wear_ && !world_) return bone;
  seen_ = bone;
  for (int n = 0; n < kNodeCount; ++n) {
    if (wear_) wear_->apply(n, bone.t_ns, seen_.node[static_cast<size_t>(n)]);
    if (world_) world_->apply(n, bone.t_ns, seen_.node[static_cast<size_t>(n)]);
  }
  return seen_;
}

int64_t SensedWorld::don_ns() const {
  if (!wear_ || wear_->params().calibration != CalibrationPose::kTable) return -1;
  return static_cast<int64_t>(std::llround(wear_->params().table_time_s * 1e9));
}

}  // namespace armtwin::sim::world
