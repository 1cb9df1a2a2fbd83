// The JSON the live view's routes send: counters, the points' column arrays, and the arm the
// page builds from the URDF.
#pragma once

#include "experiments/twin/ingest.hpp"
#include "experiments/twin/live_feed.hpp"
#include "experiments/twin/web/web_view.hpp"
#include "models/scene.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace armtwin::experiments::twin::web_json {

using nlohmann::json;

// v rounded to a step of 1/per_unit: 0.001 deg is far below what a plot shows, and device time
// is whole microseconds, so the numbers print short ("37.5", not "37.500001907348633").
double rounded(double v, double per_unit);

json counters_json(const IngestCounters& c);
json server_json(const WebViewCounters& c);
// Column arrays, one entry per point; angles [deg], t [s] since the session's first frame.
json points_json(const std::vector<LivePoint>& points);
// The arm as the page draws it: the URDF text, each link's segment and pose in it, the segments'
// frames and the nodes' sensor frames (available: false for an empty path).
json arm_json(const std::string& urdf_path, const models::NodeMount& upper,
              const models::NodeMount& fore);

}  // namespace armtwin::experiments::twin::web_json
