#include "experiments/runner/faults_config.hpp"

#include "firmware/drivers/ak8975.hpp"
#include "firmware/drivers/icm20602.hpp"
#include "sim/truth/motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace armtwin::experiments {
namespace {

using sim::bus::ChipFault;
using sim::bus::ChipFaultKind;

struct ChipKinds {
  const char* chip;
  std::vector<std::string> kinds;
};

const std::vector<ChipKinds>& chip_kinds() {
  static const std::vector<ChipKinds> k = {
      {"icm20602",
       {"absent", "wrong_id", "transient", "stop", "stuck", "saturate_acc", "saturate_gyro"}},
      {"ak8975", {"absent", "wrong_id", "transient", "stop", "stuck", "derr", "hofl"}},
      {"link", {"drop", "corrupt"}},
      {"node", {"reset"}},
  };
  return k;
}

bool takes_rate(const std::string& kind) {
  return kind == "transient" || kind == "derr" || kind == "hofl" || kind == "drop" ||
         kind == "corrupt";
}

ChipFaultKind chip_kind(const std::string& kind) {
  for (int i = 0; i < sim::bus::kChipFaultKindCount; ++i) {
    const auto k = static_cast<ChipFaultKind>(i);
    if (kind == sim::bus::chip_fault_name(k)) return k;
  }
  return ChipFaultKind::kAbsent;  // unreachable: the kind was checked against chip_kinds()
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", s);
  return buf;
}

int64_t to_ns(double s) {
  return std::isfinite(s) ? std::llround(s * 1e9) : sim::bus::kForever;
}

FaultSpec read_one(TableReader t, double duration_s) {
  FaultSpec f;
  const std::string node = t.choice("node", {"upper_arm", "forearm"});
  f.node = node == "upper_arm" ? 0 : 1;
  std::vector<std::string> chips;
  for (const auto& c : chip_kinds()) chips.emplace_back(c.chip);
  f.chip = t.choice("chip", chips);
  for (const auto& c : chip_kinds())
    if (f.chip == c.chip) f.kind = t.choice("kind", c.kinds);

  f.start_s = t.quantity("start", Dimension::kTime, 0.0);
  if (!std::isfinite(f.start_s) || f.start_s < 0)
    t.fail("start", "must be finite and not negative");
  if (f.start_s >= duration_s)
    t.fail("start", seconds_text(f.start_s) + " is not before the end of the run (" +
                        seconds_text(duration_s) + "): the fault would never act");
  f.stop_s = std::numeric_limits<double>::infinity();
  if (f.kind == "reset") {
    if (t.has("stop")) t.fail("stop", "a reset happens at `start`; it has no stop");
  } else if (t.has("stop")) {
    f.stop_s = t.quantity("stop", Dimension::kTime);
    if (!std::isfinite(f.stop_s)) t.fail("stop", "must be finite (leave it out: to the end)");
    if (!(f.stop_s > f.start_s))
      t.fail("stop", "must come after start (" + seconds_text(f.start_s) + ")");
  }

  if (takes_rate(f.kind)) {
    f.rate = t.number("rate", 1.0);
    if (!(f.rate > 0.0 && f.rate <= 1.0))
      t.fail("rate", "must lie in (0, 1]: the probability per " +
                         std::string(f.kind == "drop" || f.kind == "corrupt" ? "byte"
                                     : f.kind == "transient"                 ? "transaction"
                                                                             : "measurement"));
  } else if (t.has("rate")) {
    t.fail("rate", "only transient, derr, hofl, drop and corrupt take a rate");
  }

  if (f.kind == "wrong_id") {
    const bool imu = f.chip == "icm20602";
    // Defaults: an MPU-9250 on the IMU's footprint; a magnetometer that reads 0x00.
    const int64_t id = t.integer("id", imu ? 0x71 : 0x00);
    if (id < 0 || id > 255) t.fail("id", "must lie in 0..255 (one register byte)");
    const int expected =
        imu ? firmware::drivers::icm20602::kWhoAmIValue : firmware::drivers::ak8975::kWiaValue;
    if (id == expected) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "0x%02X is the identity the firmware expects: not a fault",
                    expected);
      t.fail("id", buf);
    }
    f.id = static_cast<int>(id);
  } else if (t.has("id")) {
    t.fail("id", "only wrong_id takes an id");
  }
  t.finish();
  return f;
}

}  // namespace

std::vector<FaultSpec> load_faults(const Scenario& sc, firmware::host::SimulatedSystemParams& sys) {
  std::vector<FaultSpec> out;
  if (!sc.source.contains("faults")) return out;
  const double duration_s = sc.truth.duration_s > 0
                                ? sc.truth.duration_s
                                : sim::motion_duration_s(sc.truth.motion, &sc.truth.rig);
  TableReader root(sc.source, sc.path, "");
  for (auto& t : root.tables("faults")) {
    const FaultSpec f = read_one(t, duration_s);
    auto& setup = sys.node[f.node];
    if (f.chip == "node") {
      setup.reset_at_ns.push_back(to_ns(f.start_s));
    } else if (f.chip == "link") {
      firmware::host::LinkFault lf;
      lf.kind = f.kind == "drop" ? firmware::host::LinkFault::Kind::kDrop
                                 : firmware::host::LinkFault::Kind::kCorrupt;
      lf.start_ns = to_ns(f.start_s);
      lf.stop_ns = to_ns(f.stop_s);
      lf.rate = f.rate;
      setup.link_faults.push_back(lf);
    } else {
      ChipFault cf;
      cf.kind = chip_kind(f.kind);
      cf.start_ns = to_ns(f.start_s);
      cf.stop_ns = to_ns(f.stop_s);
      cf.rate = f.rate;
      cf.id = static_cast<uint8_t>(std::max(f.id, 0));
      (f.chip == "icm20602" ? setup.imu_faults : setup.mag_faults).push_back(cf);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace armtwin::experiments
