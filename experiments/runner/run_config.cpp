#include "experiments/runner/run_config.hpp"

#include "experiments/tuning/fusion_file.hpp"
#include "sim/sensors/identify.hpp"
#include "sim/sensors/param_file.hpp"

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace armtwin::experiments {
namespace {

constexpr const char* kNodeKeys[2] = {"upper_arm", "forearm"};

}  // namespace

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
    // the working directory, else to the scenario's folder.
    if (sensors->has("file")) {
      std::string file = sensors->string("file");
      const auto beside = std::filesystem::path(sc.path).parent_path() / file;
      if (!std::filesystem::exists(file) && std::filesystem::exists(beside)) file = beside.string();
      if (!std::filesystem::exists(file)) sensors->fail("file", "no such file: " + file);
      const sim::sensors::SensorFile f = sim::sensors::load_sensor_file(file);
      imu = f.imu;
      mag = f.mag;
    }
    if (const auto* t = sc.source["sensors"]["icm20602"].as_table()) {
      (void)sensors->sub("icm20602");
      imu = sim::sensors::load_icm20602_params(*t, sc.path, imu, "sensors.icm20602");
    }
    if (const auto* t = sc.source["sensors"]["ak8975"].as_table()) {
      (void)sensors->sub("ak8975");
      mag = sim::sensors::load_ak8975_params(*t, sc.path, mag, "sensors.ak8975");
    }
    for (int n = 0; n < 2; ++n) {
      sys.node[n].imu = imu;
      sys.node[n].mag = mag;
      auto node = sensors->sub(kNodeKeys[n]);
      if (!node) continue;
      const std::string prefix = std::string("sensors.") + kNodeKeys[n];
      if (const auto* t = sc.source["sensors"][kNodeKeys[n]]["icm20602"].as_table()) {
        (void)node->sub("icm20602");
        sys.node[n].imu =
            sim::sensors::load_icm20602_params(*t, sc.path, imu, prefix + ".icm20602");
      }
      if (const auto* t = sc.source["sensors"][kNodeKeys[n]]["ak8975"].as_table()) {
        (void)node->sub("ak8975");
        sys.node[n].mag = sim::sensors::load_ak8975_params(*t, sc.path, mag, prefix + ".ak8975");
      }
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
    tuning::FilterSettings fs{fw.algorithm, fw.fusion, fw.madgwick, fw.vqf};
    tuning::read_filter_settings(*f, fs);
    auto& m = fs.mahony_ekf.mahony;
    m.declination_rad =
        static_cast<float>(f->quantity("declination", Dimension::kAngle, m.declination_rad));
    m.use_magnetometer = f->boolean("use_magnetometer", m.use_magnetometer);
    tuning::share_site(fs);
    fw.algorithm = fs.algorithm;
    fw.fusion = fs.mahony_ekf;
    fw.madgwick = fs.madgwick;
    fw.vqf = fs.vqf;
    const double calib = f->quantity("calibration", Dimension::kTime, fw.calibration_ticks * 1e-3);
    if (calib < 0) f->fail("calibration", "must not be negative");
    fw.calibration_ticks = static_cast<uint32_t>(std::lround(calib * 1e3));
    fw.level_accel_calibration = f->boolean("level_calibration", fw.level_accel_calibration);
    f->finish();
  }
  sys.node[1].firmware = fw;

  if (auto s = root.sub("scoring")) {
    if (s->has("window")) {
      const auto w = s->strings("window");
      if (w.size() != 2) s->fail("window", "expected [\"<begin> s\", \"<end> s\"]");
      std::string why;
      const auto b = parse_quantity(w[0], Dimension::kTime, &why);
      const auto e = b ? parse_quantity(w[1], Dimension::kTime, &why) : std::nullopt;
      if (!b || !e) s->fail("window", why);
      if (!(*e > *b)) s->fail("window", "the end must come after the beginning");
      rc.window = Window{*b, *e};
    }
    rc.settle_band_rad = s->quantity("settle_band", Dimension::kAngle, rc.settle_band_rad);
    s->finish();
  }
  return rc;
}

}  // namespace armtwin::experiments
