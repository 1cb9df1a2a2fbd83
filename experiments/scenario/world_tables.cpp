// [disturbances] and [wear] of a scenario file (docs/world.md).
#include "experiments/scenario/scenario_tables.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <variant>
#include <vector>

namespace armtwin::experiments::scenario_tables {
namespace {

// The fastest steady strap creep [rad/s]: 10 deg/s turns the node a full circle in 36 s.
constexpr double kMaxSlipRateRadS = 10.0 * std::numbers::pi / 180.0;

// Node names of a `nodes` key: "upper_arm", "forearm"; absent: both.
sim::world::NodeSet read_nodes(TableReader& t) {
  if (!t.has("nodes")) return sim::world::kAllNodes;
  sim::world::NodeSet out = {false, false};
  for (const auto& name : t.strings("nodes")) {
    if (name == "upper_arm")
      out[static_cast<size_t>(sim::Node::kUpperArm)] = true;
    else if (name == "forearm")
      out[static_cast<size_t>(sim::Node::kForearm)] = true;
    else
      t.fail("nodes", "\"" + name + "\" is not a node; nodes are \"upper_arm\", \"forearm\"");
  }
  if (!out[0] && !out[1]) t.fail("nodes", "must name at least one node");
  return out;
}

// Start and stop of a time-limited disturbance ("stop" absent: the end of the run); it must
// start before the run of `run_s` ends, or it would never act.
void read_start_stop(TableReader& t, double& start_s, double& stop_s, double run_s) {
  start_s = read_time(t, "start", start_s, false);
  if (start_s >= run_s)
    t.fail("start", seconds_text(start_s) + " is not before the run ends at " +
                        seconds_text(run_s) + ": the disturbance would never act");
  if (t.has("stop")) {
    stop_s = read_time(t, "stop", std::nullopt, false);
    if (stop_s < start_s) t.fail("stop", "must not come before start");
  }
}

// A 3x3 matrix given as three row keys, each three quantities; an absent row keeps the
// fallback's.
Eigen::Matrix3d read_rows(TableReader& t, const char* const (&rows)[3], Dimension d,
                          const Eigen::Matrix3d& fallback) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    m.row(i) = t.vector3(rows[i], d, Eigen::Vector3d(fallback.row(i).transpose())).transpose();
  return m;
}

// Each table of `key` ([a.b] or [[a.b]]) read by `read` into a fresh X; then its `nodes`, and
// every key of it must have been read.
template <typename X, typename Read>
void read_each(TableReader& t, std::string_view key, std::vector<X>& out, Read read) {
  for (TableReader r : t.tables(key)) {
    X x;
    read(r, x);
    x.nodes = read_nodes(r);
    r.finish();
    out.push_back(x);
  }
}

// A direction key: three plain numbers (normalised on use). Absent: the fallback.
Eigen::Vector3d read_axis(TableReader& t, std::string_view key, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d v = t.vector3(key, Dimension::kDimensionless, fallback);
  if (t.has(key) && v.norm() < 1e-12) t.fail(key, "must not be the zero vector");
  return v;
}

// How long a motion holds still from t = 0 [s]: the time the nodes have to calibrate and be donned.
double initial_rest_s(const sim::MotionSpec& motion, std::string* key) {
  struct V {
    std::string* key;
    double operator()(const sim::Rest& r) const {
      *key = "motion.duration";
      return r.duration_s;
    }
    double operator()(const sim::Hold& h) const {
      *key = "motion.duration";
      return h.duration_s;
    }
    double operator()(const sim::ElbowRamp& e) const {
      *key = "motion.hold_before";
      return e.hold_before_s;
    }
    double operator()(const sim::SmoothRandom& r) const {
      *key = "motion.lead_in";
      return r.lead_in_s;
    }
    double operator()(const sim::RigSwing& r) const {
      *key = "motion.lead_in + motion.dwell";
      return r.lead_in_s + r.dwell_s;
    }
  };
  return std::visit(V{key}, motion);
}

}  // namespace

// [disturbances]: what disturbs the truth the chips see (sim/world, docs/world.md).
sim::world::DisturbanceParams read_disturbances(TableReader t, double run_s, double rate_hz) {
  namespace w = sim::world;
  w::DisturbanceParams p;
  for (const auto& key : t.keys()) {
    if (key != "dipole" && key != "attached_magnet" && key != "gradient" && key != "tapping" &&
        key != "vibration") {
      t.fail(key,
             "unknown key; [disturbances] holds dipole, attached_magnet, gradient, tapping, "
             "vibration");
    }
  }
  read_each(t, "dipole", p.dipoles, [&](TableReader& d, w::StationaryDipole& x) {
    x.p_W = d.vector3("position", Dimension::kLength);
    x.moment_W = d.vector3("moment", Dimension::kMagneticMoment);
    x.min_distance_m = read_positive(d, "min_distance", Dimension::kLength, x.min_distance_m);
  });
  read_each(t, "attached_magnet", p.attached_magnets, [&](TableReader& a, w::AttachedMagnet& x) {
    x.r_S = a.vector3("position", Dimension::kLength);
    if (x.r_S.norm() < 1e-3)
      a.fail("position", "the magnet must be at least 1 mm from the sensor (r = 0 is inside it)");
    x.moment_S = a.vector3("moment", Dimension::kMagneticMoment);
    const char* const rows[3] = {"soft_iron_x", "soft_iron_y", "soft_iron_z"};
    x.soft_iron_S = read_rows(a, rows, Dimension::kDimensionless, Eigen::Matrix3d::Identity());
    if (!(x.soft_iron_S.determinant() > 0.0))
      a.fail(a.has("soft_iron_x") ? "soft_iron_x" : "",
             "soft iron must have a positive determinant (it cannot flip or flatten the field)");
  });
  read_each(t, "gradient", p.gradients, [&](TableReader& g, w::FieldGradient& x) {
    x.p0_W = g.vector3("origin", Dimension::kLength, x.p0_W);
    const char* const rows[3] = {"gradient_x", "gradient_y", "gradient_z"};
    x.G_uT_per_m = read_rows(g, rows, Dimension::kMagneticGradient, Eigen::Matrix3d::Zero());
    // Errors point at a row the file gives: one of the asymmetric pair, or the last for a trace.
    const Eigen::Matrix3d asym = (x.G_uT_per_m - x.G_uT_per_m.transpose()).cwiseAbs();
    Eigen::Index i_max = 0, j_max = 0;
    if (asym.maxCoeff(&i_max, &j_max) > x.tolerance_uT_per_m) {
      int i = static_cast<int>(std::max(i_max, j_max));
      int j = static_cast<int>(std::min(i_max, j_max));
      if (!g.has(rows[i])) std::swap(i, j);
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "the gradient must be symmetric (a curl-free field): dB%c/d%c = %.6g uT/m but "
                    "dB%c/d%c = %.6g uT/m",
                    "xyz"[i], "xyz"[j], x.G_uT_per_m(i, j), "xyz"[j], "xyz"[i], x.G_uT_per_m(j, i));
      g.fail(rows[i], buf);
    }
    if (std::abs(x.G_uT_per_m.trace()) > x.tolerance_uT_per_m) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "the gradient must be traceless (a divergence-free field): dBx/dx + dBy/dy + "
                    "dBz/dz = %.6g uT/m",
                    x.G_uT_per_m.trace());
      g.fail(g.has(rows[2]) ? rows[2] : g.has(rows[1]) ? rows[1] : rows[0], buf);
    }
  });
  read_each(t, "tapping", p.tapping, [&](TableReader& k, w::Tapping& x) {
    x.rate_hz = read_positive(k, "rate", Dimension::kFrequency, x.rate_hz);
    x.regular = k.choice("timing", {"poisson", "regular"}, "poisson") == "regular";
    x.peak_accel_mps2 =
        read_non_negative(k, "peak_accel", Dimension::kAcceleration, x.peak_accel_mps2);
    x.peak_rate_rad_s =
        read_non_negative(k, "peak_rate", Dimension::kAngularRate, x.peak_rate_rad_s);
    x.duration_s = read_time(k, "duration", x.duration_s, true);
    // Taps are added to the truth at its samples: a shorter one falls between them.
    if (x.duration_s * rate_hz < 2) {
      k.fail("duration", seconds_text(x.duration_s) +
                             " is shorter than two truth samples (1 / [truth] rate = " +
                             seconds_text(1 / rate_hz) + "): the tap would be missed");
    }
    if (x.rate_hz * x.duration_s > 1) {
      k.fail("rate", "taps of " + seconds_text(x.duration_s) +
                         " at this rate would overlap into a continuous shake: rate * duration "
                         "must be at most 1 (use [disturbances.vibration])");
    }
    x.amplitude_spread =
        k.quantity("amplitude_spread", Dimension::kDimensionless, x.amplitude_spread);
    if (x.amplitude_spread < 0 || x.amplitude_spread > 1)
      k.fail("amplitude_spread", "must be in [0, 1] (0 % to 100 %)");
    x.accel_axis_S = read_axis(k, "accel_axis", x.accel_axis_S);
    x.rate_axis_S = read_axis(k, "rate_axis", x.rate_axis_S);
    read_start_stop(k, x.start_s, x.stop_s, run_s);
  });
  read_each(t, "vibration", p.vibration, [&](TableReader& v, w::Vibration& x) {
    x.frequency_hz = read_positive(v, "frequency", Dimension::kFrequency, x.frequency_hz);
    x.accel_amplitude_mps2 =
        read_non_negative(v, "accel_amplitude", Dimension::kAcceleration, x.accel_amplitude_mps2);
    x.rate_amplitude_rad_s =
        read_non_negative(v, "rate_amplitude", Dimension::kAngularRate, x.rate_amplitude_rad_s);
    for (const auto& h : v.strings("harmonics", std::vector<std::string>{})) {
      std::string why;
      const auto r = parse_quantity(h, Dimension::kDimensionless, &why);
      if (!r) v.fail("harmonics", why);
      if (*r < 0) v.fail("harmonics", "relative amplitudes must not be negative");
      x.harmonics.push_back(*r);
    }
    // The vibration is added to the truth at its samples: its highest harmonic must stay below
    // their Nyquist frequency, or it aliases into a slower, wrong one.
    const double top_hz = x.frequency_hz * static_cast<double>(1 + x.harmonics.size());
    if (top_hz >= 0.5 * rate_hz) {
      char buf[220];
      std::snprintf(buf, sizeof buf,
                    "its highest harmonic (%.6g Hz) must lie below half the truth rate (%.6g Hz "
                    "of [truth] rate): the truth samples it and it would alias",
                    top_hz, 0.5 * rate_hz);
      v.fail(x.harmonics.empty() ? "frequency" : "harmonics", buf);
    }
    x.accel_axis_S = read_axis(v, "accel_axis", x.accel_axis_S);
    x.rate_axis_S = read_axis(v, "rate_axis", x.rate_axis_S);
    x.random_phase = v.boolean("random_phase", x.random_phase);
    read_start_stop(v, x.start_s, x.stop_s, run_s);
  });
  // The model's own checks, so code-built and file-read params pass the same gate.
  try {
    sim::world::validate(p);
  } catch (const std::invalid_argument& e) {
    t.fail("", e.what());
  }
  return p;
}

// [wear]: the nodes strapped on the arm (sim/world/wear.hpp, docs/world.md "Worn nodes").
sim::world::WearParams read_wear(TableReader t, const sim::MotionSpec& motion, double run_s) {
  namespace w = sim::world;
  w::WearParams p;
  // Checked by hand, so the error lists the keys [wear] holds.
  static const char* const kKeys[] = {"misalignment_std", "tissue",
                                      "tissue_frequency", "tissue_damping",
                                      "tissue_rotation",  "tissue_translation",
                                      "slip_rate",        "slip",
                                      "calibration",      "table_time",
                                      "don_time",         "nodes"};
  for (const auto& key : t.keys()) {
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      t.fail(key,
             "unknown key; [wear] holds misalignment_std, tissue, tissue_frequency, "
             "tissue_damping, tissue_rotation, tissue_translation, slip_rate, slip, calibration, "
             "table_time, don_time, nodes");
    }
  }
  auto non_negative = [&](std::string_view key, double v) {
    if (!std::isfinite(v) || v < 0) t.fail(key, "must be finite and not negative");
    return v;
  };
  auto positive = [&](std::string_view key, double v) {
    if (!std::isfinite(v) || v <= 0) t.fail(key, "must be positive");
    return v;
  };
  p.misalignment_std_rad =
      non_negative("misalignment_std",
                   t.quantity("misalignment_std", Dimension::kAngle, p.misalignment_std_rad));
  if (p.misalignment_std_rad > std::numbers::pi)
    t.fail("misalignment_std", "must be at most 180 deg (a spread of mounting angles)");
  p.tissue.enabled = t.boolean("tissue", p.tissue.enabled);
  p.tissue.frequency_hz =
      positive("tissue_frequency",
               t.quantity("tissue_frequency", Dimension::kFrequency, p.tissue.frequency_hz));
  p.tissue.damping_ratio =
      non_negative("tissue_damping",
                   t.quantity("tissue_damping", Dimension::kDimensionless, p.tissue.damping_ratio));
  p.tissue.rotation = t.boolean("tissue_rotation", p.tissue.rotation);
  p.tissue.translation = t.boolean("tissue_translation", p.tissue.translation);
  p.slip_rate_rad_s = t.quantity("slip_rate", Dimension::kAngularRate, p.slip_rate_rad_s);
  if (!std::isfinite(p.slip_rate_rad_s)) t.fail("slip_rate", "must be finite");
  if (std::abs(p.slip_rate_rad_s) > kMaxSlipRateRadS)
    t.fail("slip_rate",
           "must be within +-10 deg/s: a strap creeps; faster is a loose node "
           "(give it as [[wear.slip]])");
  for (TableReader s : t.tables("slip")) {
    w::StrapSlip x;
    x.t_s = s.quantity("at", Dimension::kTime);
    if (!std::isfinite(x.t_s) || x.t_s < 0) s.fail("at", "must be finite and not negative");
    if (x.t_s >= run_s)
      s.fail("at", seconds_text(x.t_s) + " is not before the run ends at " + seconds_text(run_s) +
                       ": the slip would never happen");
    x.angle_rad = s.quantity("angle", Dimension::kAngle);
    if (!std::isfinite(x.angle_rad)) s.fail("angle", "must be finite");
    x.duration_s = read_time(s, "duration", x.duration_s, true);
    s.finish();
    p.slips.push_back(x);
  }
  const std::string cal = t.choice("calibration", {"table", "in_place"}, "table");
  p.calibration = cal == "table" ? w::CalibrationPose::kTable : w::CalibrationPose::kInPlace;
  p.table_time_s =
      positive("table_time", t.quantity("table_time", Dimension::kTime, p.table_time_s));
  p.don_time_s = positive("don_time", t.quantity("don_time", Dimension::kTime, p.don_time_s));
  p.nodes = read_nodes(t);
  if (p.calibration == w::CalibrationPose::kTable) {
    // The subject holds the start pose while the nodes lie on the table and are strapped on.
    std::string rest_key;
    const double rest = initial_rest_s(motion, &rest_key);
    if (p.worn_from_s() > rest + 1e-9) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "calibration on the table needs the arm still for table_time + don_time = "
                    "%.6g s, but the motion holds still for %.6g s (%s); lengthen %s or shorten "
                    "table_time / don_time",
                    p.worn_from_s(), rest, rest_key.c_str(), rest_key.c_str());
      t.fail(t.has("don_time")     ? "don_time"
             : t.has("table_time") ? "table_time"
                                   : "calibration",
             buf);
    }
  }
  if (const std::string why = w::why_invalid(p); !why.empty()) t.fail("", why);
  return p;
}

}  // namespace armtwin::experiments::scenario_tables
