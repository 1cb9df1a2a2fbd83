// What the chips sense: the bone's truth through the worn node ([wear]) and the world's
// disturbances ([disturbances]), in that order. The runner and the simulated device both step
// their nodes on it, so a scenario gives the same readings whichever of them runs it.
#pragma once

#include "sim/truth/truth_sample.hpp"
#include "sim/world/disturbances.hpp"
#include "sim/world/wear.hpp"

#include <cstdint>
#include <optional>

namespace armtwin::sim::world {

class SensedWorld {
 public:
  // Seeds the wear's and the disturbances' streams from `seed` (std::invalid_argument on bad
  // params, naming the field).
  SensedWorld(const std::optional<WearParams>& wear, const DisturbanceParams& disturbances,
              uint64_t seed);

  // The sample the chips see at `bone` (times increasing): `bone` itself when nothing is worn
  // or disturbed, else a copy with both applied. Valid until the next call.
  const TruthSample& sensed(const TruthSample& bone);

  const WearModel* wear() const { return wear_ ? &*wear_ : nullptr; }
  // From this time on the nodes are worn at rest; 0 when nothing is worn [s].
  double worn_from_s() const { return wear_ ? wear_->params().worn_from_s() : 0.0; }
  // When the nodes leave the table to be donned [ns]; -1 when they are not calibrated on one.
  int64_t don_ns() const;

 private:
  std::optional<WearModel> wear_;
  std::optional<DisturbanceModel> world_;
  TruthSample seen_;
};

}  // namespace armtwin::sim::world
