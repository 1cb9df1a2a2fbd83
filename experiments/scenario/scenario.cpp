#include "experiments/scenario/scenario.hpp"

#include "experiments/scenario/scenario_tables.hpp"
#include "models/arm_model.hpp"
#include "sim/io/data_dir.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <utility>
#include <variant>

namespace armtwin::experiments {
namespace scenario_tables {

std::string deg_text(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g deg", rad * kRadToDeg);
  return buf;
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", s);
  return buf;
}

std::string longer_than_a_run(double s) {
  return seconds_text(s) + " is longer than a run may last (at most " +
         seconds_text(kMaxRunDurationS) + ", one day)";
}

// A time key: not negative (`positive`: above 0) and no longer than a run may last.
double read_time(TableReader& t, std::string_view key, std::optional<double> fallback,
                 bool positive) {
  const double v = t.quantity(key, Dimension::kTime, fallback);
  if (positive ? !(v > 0) : v < 0)
    t.fail(key, positive ? "must be positive" : "must not be negative");
  if (v > kMaxRunDurationS) t.fail(key, longer_than_a_run(v));
  return v;
}

double read_positive(TableReader& t, std::string_view key, Dimension d, double fallback) {
  const double v = t.quantity(key, d, fallback);
  if (v <= 0) t.fail(key, "must be positive");
  return v;
}

double read_non_negative(TableReader& t, std::string_view key, Dimension d, double fallback) {
  const double v = t.quantity(key, d, fallback);
  if (v < 0) t.fail(key, "must not be negative");
  return v;
}

// An integer key within [lo, hi], checked before it is narrowed.
int read_int(TableReader& t, std::string_view key, int64_t fallback, int64_t lo, int64_t hi) {
  const int64_t v = t.integer(key, fallback);
  if (v < lo || v > hi)
    t.fail(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                    std::to_string(v));
  return static_cast<int>(v);
}

}  // namespace scenario_tables

namespace {

using namespace scenario_tables;

// The largest field_W [uT]: ten times the AK8975's range; the Earth's field is 25 to 65 uT.
constexpr double kMaxFieldUT = 10000.0;
// control_bandwidth times the physics step at most: the computed-torque PD loop (w = 2 pi f) is
// stable up to about f dt = 0.1 (measured: stable at 500 Hz, unstable at 700 Hz with 0.25 ms);
// 0.02 keeps a margin of five.
constexpr double kMaxBandwidthTimesStep = 0.02;

// The scenario's name names its output directory out/<name>/: one plain path component.
std::string why_not_a_plain_name(const std::string& name) {
  if (name.empty()) return "must not be empty (it names the output directory out/<name>/)";
  if (name == "." || name == "..")
    return "\"" + name + "\" is not a name (it names the output directory out/<name>/)";
  for (const char c : name) {
    if (c == '/' || c == '\\')
      return "\"" + name +
             "\" holds a path separator; the name is one directory name inside out/, e.g. "
             "\"elbow_10dps\"";
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return "must not hold control characters (it names the output directory out/<name>/)";
  }
  return "";
}

Scenario read(toml::table root_table, const std::string& path) {
  Scenario sc;
  sc.path = path;
  // Moved, not copied: a copied toml++ node drops its source position, and the later stages'
  // errors name the line of a key in sc.source.
  sc.source = std::move(root_table);
  TableReader root(sc.source, path, "");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();

  auto meta = root.sub("scenario");
  if (!meta) root.fail("", "missing the [scenario] table");
  sc.name = meta->string("name", std::filesystem::path(path).stem().string());
  if (const std::string why = why_not_a_plain_name(sc.name); !why.empty())
    meta->fail(meta->has("name") ? "name" : "",
               meta->has("name") ? why : "the file's stem as name: " + why);
  sc.description = meta->string("description", "");
  const int64_t seed = meta->integer("seed", 1);
  if (seed < 0) meta->fail("seed", "must not be negative");
  sc.seed = static_cast<uint64_t>(seed);
  const double duration = read_time(*meta, "duration", 0.0, false);
  meta->finish();

  auto& tc = sc.truth;
  tc.duration_s = duration;
  auto truth = root.sub("truth");
  if (!truth) root.fail("", "missing the [truth] table");
  const std::string scene = truth->choice("scene", {"arm", "rig"});
  tc.scene = scene == "arm" ? sim::SceneKind::kArm : sim::SceneKind::kRig;
  if (truth->has("urdf")) {
    // Relative paths are taken from the working directory first (the repo root for the shipped
    // scenarios), then from the scenario file's directory.
    std::string urdf = truth->string("urdf");
    if (!sim::io::path_exists(urdf) && sim::io::path_exists((base / urdf).string()))
      urdf = (base / urdf).string();
    if (!sim::io::path_exists(urdf)) truth->fail("urdf", "no such file: " + urdf);
    tc.arm_urdf_path = urdf;
  } else if (!sim::io::path_exists(tc.arm_urdf_path)) {
    // The default model, found in the data directory when run from elsewhere.
    tc.arm_urdf_path = sim::io::data_path("models/arm.urdf");
    if (tc.scene == sim::SceneKind::kArm && !sim::io::path_exists(tc.arm_urdf_path))
      truth->fail("scene", "the arm's model " + tc.arm_urdf_path +
                               " is missing (give [truth] urdf, or set ARMTWIN_DATA_DIR to "
                               "armtwin's data directory)");
  }
  // The truth generator's rules (sim/truth/truth_generator.cpp), checked here to name the key.
  tc.rate_hz = truth->quantity("rate", Dimension::kFrequency, tc.rate_hz);
  if (!(tc.rate_hz > 0)) truth->fail("rate", "must be positive");
  const double period_ns = 1e9 / tc.rate_hz;
  if (!(period_ns >= 1) || std::abs(period_ns - std::round(period_ns)) > 1e-6)
    truth->fail("rate",
                "the output period 1 / rate must be a whole number of nanoseconds "
                "(e.g. \"1000 Hz\", \"500 Hz\", \"2000 Hz\")");
  const double period_s = std::round(period_ns) * 1e-9;
  tc.physics_dt_s = truth->quantity("physics_dt", Dimension::kTime, tc.physics_dt_s);
  if (truth->has("physics_dt") && !(tc.physics_dt_s > 0))
    truth->fail("physics_dt", "must be positive (leave it out for the scene's default)");
  const double dt_s = tc.physics_dt_s > 0                ? tc.physics_dt_s
                      : tc.scene == sim::SceneKind::kRig ? 1e-4
                                                         : 0.25e-3;
  const double substeps = std::round(period_s / dt_s);
  if (substeps < 1 || std::abs(substeps * dt_s - period_s) > 1e-9 * period_s) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the physics step %.6g ms must divide the output period 1 / rate = %.6g ms "
                  "into a whole number of steps",
                  dt_s * 1e3, period_s * 1e3);
    truth->fail(truth->has("physics_dt") ? "physics_dt" : "rate", buf);
  }
  tc.m_W_uT = truth->vector3("field_W", Dimension::kMagneticField, tc.m_W_uT);
  if (tc.m_W_uT.norm() > kMaxFieldUT) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "|field_W| = %.6g uT is no Earth field: at most %.6g uT (the Earth's is 25 to "
                  "65 uT; the AK8975 saturates at 1229 uT)",
                  tc.m_W_uT.norm(), kMaxFieldUT);
    truth->fail("field_W", buf);
  }
  tc.scene_options.magnetic_W_uT = tc.m_W_uT;
  tc.control_bandwidth_hz =
      truth->quantity("control_bandwidth", Dimension::kFrequency, tc.control_bandwidth_hz);
  if (!(tc.control_bandwidth_hz > 0)) truth->fail("control_bandwidth", "must be positive");
  if (tc.control_bandwidth_hz * dt_s > kMaxBandwidthTimesStep) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%.6g Hz is too fast for the physics step of %.6g ms: at most 1 / (50 "
                  "physics_dt) = %.6g Hz, or the tracking controller is not stable",
                  tc.control_bandwidth_hz, dt_s * 1e3, kMaxBandwidthTimesStep / dt_s);
    truth->fail("control_bandwidth", buf);
  }
  std::optional<models::ArmModel> arm;
  if (tc.scene == sim::SceneKind::kArm) {
    try {
      arm = models::load_arm_urdf(tc.arm_urdf_path);
    } catch (const models::ModelError& e) {
      truth->fail("urdf", e.what());
    }
  }
  if (auto mounts = truth->sub("mount")) {
    // Segment lengths: proximal to distal joint, as models/scene.cpp places the node sites.
    auto segment_m = [&](std::string_view distal) {
      return arm->find_joint(distal)->X_PJ.translation().norm();
    };
    const double upper_m = arm ? segment_m("elbow_flexion") : 0.0;
    const double fore_m = arm ? segment_m(models::kWristJoint) : 0.0;
    if (auto m = mounts->sub("upper_arm"))
      tc.scene_options.upper_arm =
          read_mount(*m, tc.scene_options.upper_arm, arm ? &upper_m : nullptr, tc.arm_urdf_path);
    if (auto m = mounts->sub("forearm"))
      tc.scene_options.forearm =
          read_mount(*m, tc.scene_options.forearm, arm ? &fore_m : nullptr, tc.arm_urdf_path);
    mounts->finish();
  }
  if (auto rig = truth->sub("rig")) {
    if (tc.scene != sim::SceneKind::kRig) rig->fail("", "[truth.rig] given but scene is \"arm\"");
    tc.rig = read_rig(*rig, tc.rig);
  }
  truth->finish();

  auto motion = root.sub("motion");
  if (!motion) root.fail("", "missing the [motion] table");
  tc.motion = read_motion(*motion, tc.scene, arm ? &*arm : nullptr, sc.seed);
  try {
    sim::validate_motion(tc.motion, arm ? &*arm : nullptr,
                         tc.scene == sim::SceneKind::kRig ? &tc.rig : nullptr);
  } catch (const std::invalid_argument& e) {
    motion->fail("", e.what());
  }
  const double run_s = run_duration_s(sc);
  if (!(run_s <= kMaxRunDurationS)) {
    // Each time of the motion is within a day, so its sum or a slow rate made it this long.
    motion->fail("", "the motion lasts " + seconds_text(run_s) +
                         ", longer than a run may last (at most " + seconds_text(kMaxRunDurationS) +
                         ", one day); shorten it or give [scenario] duration");
  }
  if (std::llround(run_s * tc.rate_hz) < 1) {
    meta->fail(meta->has("duration") ? "duration" : "", "the run (" + seconds_text(run_s) +
                                                            ") is shorter than one truth sample (" +
                                                            seconds_text(period_s) + ")");
  }
  if (auto wear = root.sub("wear")) sc.wear = read_wear(*wear, tc.motion, run_s);
  if (auto d = root.sub("disturbances")) sc.disturbances = read_disturbances(*d, run_s, tc.rate_hz);
  // The stages after the truth (sensors, fusion, clocks, scoring, faults) read their own tables;
  // until then they are accepted here and checked by their loaders.
  for (const char* later : {"sensors", "fusion", "clocks", "scoring"}) (void)root.sub(later);
  root.accept("faults");  // [[faults]]: experiments/runner/faults_config.hpp
  root.finish();
  return sc;
}

}  // namespace

double run_duration_s(const Scenario& sc) {
  const auto& tc = sc.truth;
  return tc.duration_s > 0 ? tc.duration_s
                           : sim::motion_duration_s(
                                 tc.motion, tc.scene == sim::SceneKind::kRig ? &tc.rig : nullptr);
}

Scenario parse_scenario(std::string_view toml_text, const std::string& path) {
  return read(parse_toml_text(toml_text, path), path);
}

Scenario load_scenario(const std::string& path) {
  if (!sim::io::path_exists(path)) throw ScenarioError(path, 0, 0, "", "no such scenario file");
  return read(parse_toml_file(path), path);
}

}  // namespace armtwin::experiments
