#include "experiments/tuning/objective.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace armtwin::experiments::tuning {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

}  // namespace

StreamMetrics stream_metrics(const StreamScore& s, const ObjectiveSpec& o) {
  StreamMetrics m;
  int nodes = 0;
  for (int n = 0; n < 2; ++n) {
    if (!o.node[n]) continue;
    const NodeScore& ns = s[n][o.method];
    ++nodes;
    m.total_rms_deg += ns.total.rms() * kRadToDeg;
    m.heading_rms_deg += ns.heading.rms() * kRadToDeg;
    m.inclination_rms_deg += ns.inclination.rms() * kRadToDeg;
    m.worst_deg = std::max(m.worst_deg, ns.total.max_abs() * kRadToDeg);
  }
  if (nodes > 0) {
    m.total_rms_deg /= nodes;
    m.heading_rms_deg /= nodes;
    m.inclination_rms_deg /= nodes;
  }
  return m;
}

double combine(const StreamMetrics& m, const ObjectiveSpec& o) {
  const double v = o.w_total_rms * m.total_rms_deg + o.w_heading_rms * m.heading_rms_deg +
                   o.w_inclination_rms * m.inclination_rms_deg + o.w_worst * m.worst_deg;
  return std::isfinite(v) ? v : kBadObjective;
}

StreamScoreOptions score_options(const ObjectiveSpec& o) {
  StreamScoreOptions so;
  so.method[0] = o.method == kBefore;
  so.method[1] = o.method == kAfter;
  so.euler = false;
  so.score_every = o.score_every;
  return so;
}

}  // namespace armtwin::experiments::tuning
