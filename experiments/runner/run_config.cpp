#include "experiments/runner/run_config.hpp"

#include "experiments/runner/faults_config.hpp"
#include "firmware/tools/fusion_file.hpp"
#include "sim/io/data_dir.hpp"
#include "sim/sensors/identify.hpp"
#include "sim/sensors/param_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace armtwin::experiments {
namespace {

constexpr const char* kNodeKeys[2] = {"upper_arm", "forearm"};
constexpr double kPi = 3.14159265358979323846;

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", s);
  return buf;
}

// An error about the run's length, at [scenario] duration if the file gives it, else at [motion].
[[noreturn]] void fail_run_length(const Scenario& sc, const std::string& why) {
  TableReader root(sc.source, sc.path, "");
  if (auto meta = root.sub("scenario"); meta && meta->has("duration")) meta->fail("duration", why);
  if (auto motion = root.sub("motion")) motion->fail("", why);
  root.fail("", why);
}

}  // namespace

void apply_fusion_file(const std::string& path, RunConfig& rc) {
  for (auto& node : rc.system.node) firmware::tools::read_fusion_file(path, node.firmware.fusion);
}

double field_declination_rad(const Eigen::Vector3d& m_W_uT) {
  return std::atan2(m_W_uT.x(), m_W_uT.y());
}

RunConfig load_run_config(const Scenario& sc) {
  RunConfig rc;
  auto& sys = rc.system;
  sys.seed = sc.seed;
  TableReader root(sc.source, sc.path, "");

  if (auto sensors = root.sub("sensors")) {
    sim::sensors::Icm20602Params imu;
    sim::sensors::Ak8975Params mag;
    // A sensor identified from a log (sim/sensors/identify.hpp, `armtwin realism` writes one per
    // trial) as the base of both nodes' chips; the tables below still override it. Relative to
    // the working directory, else to the scenario's folder (sim::io::resolve_path).
    if (sensors->has("file")) {
      const std::string file = sensors->path("file");
      if (!sim::io::path_exists(file)) sensors->fail("file", "no such file: " + file);
      const sim::sensors::SensorFile f = sim::sensors::load_sensor_file(file);
      imu = f.imu;
      mag = f.mag;
    }
    // Each chip's table is read by its own loader, on the same parsed file (true positions).
    if (auto t = sensors->sub("icm20602"))
      imu = sim::sensors::load_icm20602_params(t->table(), sc.path, imu, t->dotted(""));
    if (auto t = sensors->sub("ak8975"))
      mag = sim::sensors::load_ak8975_params(t->table(), sc.path, mag, t->dotted(""));
    for (int n = 0; n < 2; ++n) {
      sys.node[n].imu = imu;
      sys.node[n].mag = mag;
      auto node = sensors->sub(kNodeKeys[n]);
      if (!node) continue;
      if (auto t = node->sub("icm20602"))
        sys.node[n].imu =
            sim::sensors::load_icm20602_params(t->table(), sc.path, imu, t->dotted(""));
      if (auto t = node->sub("ak8975"))
        sys.node[n].mag = sim::sensors::load_ak8975_params(t->table(), sc.path, mag, t->dotted(""));
      sys.node[n].mag_attached = node->boolean("mag_attached", true);
      node->finish();
    }
    sensors->finish();
  } else {
    for (auto& n : sys.node) {
      n.imu = sim::sensors::Icm20602Params{};
      n.mag = sim::sensors::Ak8975Params{};
    }
  }

  // Both nodes run the same firmware build, so [fusion] applies to both.
  auto& fw = sys.node[0].firmware;
  fw.fusion.mahony.declination_rad = static_cast<float>(field_declination_rad(sc.truth.m_W_uT));
  fw.madgwick.declination_rad = fw.fusion.mahony.declination_rad;
  fw.vqf.declination_rad = fw.fusion.mahony.declination_rad;
  if (auto f = root.sub("fusion")) {
    // Every filter's keys, then the site's declination and magnetometer switch for all of them.
    firmware::tools::FilterSettings fs{fw.algorithm, fw.fusion, fw.madgwick, fw.vqf};
    firmware::tools::read_filter_settings(*f, fs);
    auto& m = fs.mahony_ekf.mahony;
    const double declination_rad = f->quantity("declination", Dimension::kAngle, m.declination_rad);
    if (std::abs(declination_rad) > kPi + 1e-9)
      f->fail("declination", "must be within [-180 deg, 180 deg]");
    m.declination_rad = static_cast<float>(declination_rad);
    m.use_magnetometer = f->boolean("use_magnetometer", m.use_magnetometer);
    firmware::tools::share_site(fs);
    fw.algorithm = fs.algorithm;
    fw.fusion = fs.mahony_ekf;
    fw.madgwick = fs.madgwick;
    fw.vqf = fs.vqf;
    const double calib = f->quantity("calibration", Dimension::kTime, fw.calibration_ticks * 1e-3);
    if (calib < 0) f->fail("calibration", "must not be negative");
    if (calib > kMaxRunDurationS)
      f->fail("calibration", seconds_text(calib) + " is longer than a run may last (at most " +
                                 seconds_text(kMaxRunDurationS) + ")");
    fw.calibration_ticks = static_cast<uint32_t>(std::lround(calib * 1e3));
    fw.level_accel_calibration = f->boolean("level_calibration", fw.level_accel_calibration);
    f->finish();
  }
  sys.node[1].firmware = fw;
  (void)load_faults(sc, sys);  // [[faults]]
  // Before its first estimate a node waits out the ICM-20602's reset and wake-up and then
  // calibrates: a run that ends by then scores nothing.
  const double run_s = run_duration_s(sc);
  const double ready_s = static_cast<double>(fw.imu.reset_wait_us + fw.imu.wake_wait_us) * 1e-6 +
                         static_cast<double>(fw.calibration_ticks) * 1e-3;
  if (run_s <= ready_s) {
    const std::string why = "the run (" + seconds_text(run_s) +
                            ") ends before the nodes have booted and calibrated (" +
                            seconds_text(ready_s) + "): nothing would be scored";
    if (auto f = root.sub("fusion"); f && f->has("calibration")) f->fail("calibration", why);
    fail_run_length(sc, why);
  }
  // Nodes calibrated on a table must have finished before they are lifted (the runner stops a
  // run that lifts a node still calibrating; this names the key before it starts).
  if (sc.wear && sc.wear->calibration == sim::world::CalibrationPose::kTable &&
      sc.wear->table_time_s <= ready_s) {
    if (auto wear = root.sub("wear")) {
      wear->fail(wear->has("table_time") ? "table_time" : "",
                 "table_time (" + seconds_text(sc.wear->table_time_s) +
                     ") must cover the boot and the [fusion] calibration period (" +
                     seconds_text(ready_s) + ")");
    }
  }

  // [clocks]: each node's oscillator (firmware/ports/host/node_clock.hpp), the slave's sync rate
  // and the master's joint-angle pairing.
  if (auto c = root.sub("clocks")) {
    const char* roles[2] = {"master", "slave"};  // node 0 upper arm = master, 1 forearm = slave
    for (int n = 0; n < 2; ++n) {
      auto& k = sys.node[n].clock;
      const std::string r = roles[n];
      k.frequency_error_ppm = c->number(r + "_ppm", 0.0);
      k.frequency_error_std_ppm = c->number(r + "_ppm_std", 0.0);
      k.drift_ppm_per_s = c->number(r + "_drift_ppm_per_s", 0.0);
      k.random_walk_ppm_per_sqrt_s = c->number(r + "_random_walk_ppm_per_sqrt_s", 0.0);
      const double offset_s = c->quantity(r + "_offset", Dimension::kTime, 0.0);
      if (offset_s > kMaxRunDurationS)
        c->fail(r + "_offset", seconds_text(offset_s) + " is longer than a run may last (at most " +
                                   seconds_text(kMaxRunDurationS) + ")");
      k.offset_ns = std::llround(offset_s * 1e9);
      for (const std::string& key : {r + "_ppm", r + "_ppm_std", r + "_drift_ppm_per_s",
                                     r + "_random_walk_ppm_per_sqrt_s"}) {
        const double v = c->number(key, 0.0);
        if (!std::isfinite(v)) c->fail(key, "must be finite");
        if (std::abs(v) >= 1e5) c->fail(key, "must lie within +-100000 ppm (10 %)");
      }
      if (k.frequency_error_std_ppm < 0) c->fail(r + "_ppm_std", "must not be negative");
      if (k.random_walk_ppm_per_sqrt_s < 0)
        c->fail(r + "_random_walk_ppm_per_sqrt_s", "must not be negative");
      if (offset_s < 0) c->fail(r + "_offset", "must not be negative");
      // The firmware's own start-up waits cover a clock's tolerance (it polls the ICM-20602's
      // reset bit and lengthens its other waits by 5 %: docs/firmware.md, "Node clocks").
    }
    if (c->has("sync_rate")) {
      const std::string v = c->string("sync_rate");
      if (v == "off") {
        sys.slave.sync_every_ticks = 0;
      } else {
        std::string why;
        const auto hz = parse_quantity(v, Dimension::kFrequency, &why);
        if (!hz) c->fail("sync_rate", why + " (or \"off\")");
        const double tick_hz = 1e6 / sys.node[1].firmware.tick_us;
        const double every = tick_hz / *hz;
        if (!(*hz > 0) || !(every >= 1) || std::abs(every - std::round(every)) > 1e-9 * every ||
            every / tick_hz > kMaxRunDurationS)
          c->fail("sync_rate",
                  "must be \"off\" or the slave's 1000 Hz loop rate divided by a "
                  "whole number of ticks (e.g. \"0.1 Hz\", \"1 Hz\", \"10 Hz\"), at least "
                  "once a day");
        sys.slave.sync_every_ticks = static_cast<uint32_t>(std::lround(every));
      }
    }
    const std::string pairing = c->choice("pairing", {"latest", "same_instant"}, "same_instant");
    sys.master.pairing = pairing == "same_instant" ? firmware::node::JointPairing::kSameInstant
                                                   : firmware::node::JointPairing::kLatest;
    c->finish();
  }

  if (auto s = root.sub("scoring")) {
    if (s->has("window")) {
      const auto w = s->strings("window");
      if (w.size() != 2) s->fail("window", "expected [\"<begin> s\", \"<end> s\"]");
      std::string why;
      const auto b = parse_quantity(w[0], Dimension::kTime, &why);
      const auto e = b ? parse_quantity(w[1], Dimension::kTime, &why) : std::nullopt;
      if (!b || !e) s->fail("window", why);
      if (!(*e > *b)) s->fail("window", "the end must come after the beginning");
      if (*b < 0) s->fail("window", "the beginning must not be negative");
      if (*b >= run_s)
        s->fail("window", "begins at " + seconds_text(*b) + ", not before the run ends at " +
                              seconds_text(run_s) + ": nothing would be scored");
      rc.window = Window{*b, *e};
    }
    rc.settle_band_rad = s->quantity("settle_band", Dimension::kAngle, rc.settle_band_rad);
    if (!(rc.settle_band_rad > 0) || rc.settle_band_rad > kPi / 2)
      s->fail("settle_band", "must be in (0 deg, 90 deg]");
    s->finish();
  }
  return rc;
}

}  // namespace armtwin::experiments
