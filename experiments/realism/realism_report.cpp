// The realism table's outputs: JSON, the printed table, and the HTML page with its plots.
#include "experiments/realism/realism.hpp"
#include "experiments/report/python.hpp"
#include "sim/io/data_dir.hpp"
#include "sim/io/text_io.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <numbers>

namespace armtwin::experiments::realism {
namespace fs = std::filesystem;
using sim::io::shell_quote;
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// A filter "fails" a trial above this total RMS [deg].
constexpr double kFailDeg = 10.0;

nlohmann::json split_json(const RmsSplit& r) {
  return {{"total_rms_deg", r.total_deg},
          {"heading_rms_deg", r.heading_deg},
          {"inclination_rms_deg", r.inclination_deg}};
}

nlohmann::json vec_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// A 3x3 matrix as its three rows.
nlohmann::json rows_json(const Eigen::Matrix3d& m) {
  return {vec_json(m.row(0)), vec_json(m.row(1)), vec_json(m.row(2))};
}

nlohmann::json dipole_json(const DipoleFit& d) {
  return {{"p_W_m", vec_json(d.p_W)},
          {"moment_W_A_m2", vec_json(d.moment_W)},
          {"residual_rms_uT", d.residual_rms_uT},
          {"residual_rms_room_only_uT", d.residual_rms_without_uT}};
}

// The goal band of the benchmark Mahony's ratio for a category (issue's table goal).
std::pair<double, double> goal_band(Category c) {
  if (c == Category::kUndisturbed) return {0.8, 1.25};
  return {0.67, 1.5};
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// A section's heading and its table up to the first row: "<h2>title</h2><table><tr><th>..."
std::string table_head(const std::string& title, std::initializer_list<const char*> columns) {
  std::string h = "<h2>" + title + "</h2><table><tr>";
  for (const char* c : columns) h += std::string("<th>") + c + "</th>";
  return h + "</tr>";
}

// "x / y / z" to two decimals.
std::string xyz_text(const Eigen::Vector3d& v) {
  return fmt("%.2f", v.x()) + " / " + fmt("%.2f", v.y()) + " / " + fmt("%.2f", v.z());
}

}  // namespace

bool within_goal(const TrialRealism& t, const FilterRealism& f) {
  const auto [lo, hi] = goal_band(t.category);
  return f.ratio_total >= lo && f.ratio_total <= hi;
}

bool verdicts_agree(const FilterRealism& f) {
  return (f.real.total_deg > kFailDeg) == (f.synthetic.mean.total_deg > kFailDeg);
}

nlohmann::json to_json(const std::vector<TrialRealism>& trials) {
  nlohmann::json j;
  j["fail_threshold_deg"] = kFailDeg;
  for (const auto& t : trials) {
    nlohmann::json o;
    o["file"] = t.path;
    o["category"] = category_name(t.category);
    const auto [lo, hi] = goal_band(t.category);
    o["ratio_goal"] = {lo, hi};
    const auto& d = t.derivation;
    o["derivation"] = {{"clock_offset_s", d.clock_offset_s},
                       {"rows", d.rows},
                       {"gyro_rms_deg_s", vec_json(d.gyro_rms_rad_s * kRadToDeg)},
                       {"gyro_rms_norm_deg_s", d.gyro_rms_norm() * kRadToDeg},
                       {"gyro_signal_rms_deg_s", d.gyro_signal_rms_rad_s * kRadToDeg},
                       {"accel_rms_mps2", vec_json(d.accel_rms_mps2)},
                       {"accel_rms_norm_mps2", d.accel_rms_norm()},
                       {"accel_dynamic_rms_mps2", d.accel_dynamic_rms_mps2},
                       {"gyro_bias_deg_s", vec_json(d.gyro_bias_rad_s * kRadToDeg)},
                       {"accel_bias_mps2", vec_json(d.accel_bias_mps2)},
                       {"gyro_map", rows_json(d.gyro_map)},
                       {"accel_map", rows_json(d.accel_map)}};
    const auto& s = t.sensor;
    o["sensor"] = {{"gyro_noise_density_deg_s_sqrt_hz", vec_json(s.gyro.noise_density * kRadToDeg)},
                   {"gyro_bias_deg_s", vec_json(s.gyro.bias * kRadToDeg)},
                   {"gyro_bias_instability_deg_s", vec_json(s.gyro.bias_instability * kRadToDeg)},
                   {"accel_noise_density_mps2_sqrt_hz", vec_json(s.accel.noise_density)},
                   {"accel_bias_mps2", vec_json(s.accel.bias)},
                   {"mag_noise_uT", s.mag_noise_uT},
                   {"field_norm_uT", s.field_norm_uT},
                   {"field_dip_deg", s.field_dip_rad * kRadToDeg},
                   {"longest_tau_s", s.gyro.longest_tau_s}};
    const auto& df = t.disturbance;
    o["disturbance"]["field"] = {{"m0_W_uT", vec_json(df.field.m0_W_uT)},
                                 {"gradient_uT_per_m_norm", df.field.G_uT_per_m.norm()},
                                 {"offset_S_uT", vec_json(df.field.offset_S_uT)},
                                 {"soft_iron_S", rows_json(df.field.soft_iron_S)},
                                 {"residual_rms_uT", df.field.residual_rms_uT}};
    if (df.dipole) o["disturbance"]["dipole"] = dipole_json(*df.dipole);
    if (df.unexplained_dipole)
      o["disturbance"]["dipole_not_found"] = dipole_json(*df.unexplained_dipole);
    if (df.attached_magnet)
      o["disturbance"]["attached_magnet"] = {
          {"hard_iron_S_uT", vec_json(df.attached_magnet->hard_iron_S_uT)},
          {"soft_iron_S_diag", vec_json(df.attached_magnet->soft_iron_S.diagonal())},
          {"residual_rms_uT", df.attached_magnet->residual_rms_uT}};
    if (df.taps)
      o["disturbance"]["tapping"] = {{"taps", df.taps->taps},
                                     {"rate_hz", df.taps->rate_hz},
                                     {"peak_accel_mps2", df.taps->peak_accel_mps2},
                                     {"peak_rate_rad_s", df.taps->peak_rate_rad_s},
                                     {"duration_s", df.taps->duration_s}};
    if (df.vibration)
      o["disturbance"]["vibration"] = {
          {"frequency_hz", df.vibration->frequency_hz},
          {"accel_amplitude_mps2", df.vibration->accel_amplitude_mps2},
          {"rate_amplitude_rad_s", df.vibration->rate_amplitude_rad_s}};
    for (const auto& f : t.filters) {
      o["filters"][f.key] = {
          {"label", f.label},
          {"real", split_json(f.real)},
          {"synthetic",
           {{"mean", split_json(f.synthetic.mean)}, {"std", split_json(f.synthetic.stddev)}}},
          {"ratio", f.ratio_total},
          {"ratio_heading", f.ratio_heading},
          {"ratio_inclination", f.ratio_inclination},
          {"within_goal", within_goal(t, f)},
          {"verdicts_agree", verdicts_agree(f)}};
    }
    o["wall_s"] = t.seconds;
    j["trials"][t.name] = o;
  }
  return j;
}

std::string format_table(const std::vector<TrialRealism>& trials) {
  std::string s;
  s += "Derived from the reference vs measured (constant bias and clock offset removed), RMS per "
       "axis norm:\n";
  char head[160];
  std::snprintf(head, sizeof head,
                "%-40s  offset ms   gyro deg/s (of signal)   accel m/s^2 (of dynamic)\n", "trial");
  s += head;
  for (const auto& t : trials) {
    const auto& d = t.derivation;
    char b[256];
    std::snprintf(b, sizeof b, "%-40s  %8.2f   %6.2f (%6.1f)           %5.2f (%5.2f)\n",
                  t.name.c_str(), d.clock_offset_s * 1e3, d.gyro_rms_norm() * kRadToDeg,
                  d.gyro_signal_rms_rad_s * kRadToDeg, d.accel_rms_norm(),
                  d.accel_dynamic_rms_mps2);
    s += b;
  }
  s += "\nRMS error [deg] total / heading / inclination: real; synthetic mean +- std over seeds; "
       "ratio synthetic/real of the total\n";
  for (const auto& t : trials) {
    s += t.name + " (" + category_name(t.category) + ")\n";
    for (const auto& f : t.filters) {
      char b[320];
      std::snprintf(
          b, sizeof b,
          "  %-48s real %6.2f / %6.2f / %6.2f   synth %6.2f+-%5.2f / %6.2f / %6.2f   "
          "ratio %5.2f%s%s\n",
          f.label.c_str(), f.real.total_deg, f.real.heading_deg, f.real.inclination_deg,
          f.synthetic.mean.total_deg, f.synthetic.stddev.total_deg, f.synthetic.mean.heading_deg,
          f.synthetic.mean.inclination_deg, f.ratio_total,
          f.key == "benchmark_mahony" ? (within_goal(t, f) ? "  in goal" : "  MISSES goal") : "",
          verdicts_agree(f) ? "" : "  VERDICTS DIFFER");
      s += b;
    }
  }
  return s;
}

void write_realism_report(const std::vector<TrialRealism>& trials, const RealismOptions& o) {
  const std::string& out = o.out_dir;
  sim::io::prepare_output_dir(out);
  sim::io::write_file_atomically(out + "/realism.json", to_json(trials).dump(2) + "\n");

  std::vector<std::string> plots;
  if (o.plots) {
    const std::string python = report::plotting_python(o.python);
    std::string script = "experiments/report/realism_plots.py";
    if (!fs::exists(script)) script = sim::io::data_path(script);
    std::string allan_script = "sim/sensors/plot_allan.py";
    if (!fs::exists(allan_script)) allan_script = sim::io::data_path(allan_script);
    for (const auto& t : trials) {
      const std::string dir = out + "/" + t.name;
      const std::string png = dir + "/errors.png";
      const std::string cmd = shell_quote(python) + " " + shell_quote(script) + " " +
                              shell_quote(dir + "/errors_real.csv") + " " +
                              shell_quote(dir + "/errors_synthetic.csv") + " " + shell_quote(png) +
                              " " + shell_quote(t.name);
      if (std::system(cmd.c_str()) != 0)
        throw std::runtime_error("realism: the plot of " + t.name + " failed: " + cmd);
      plots.push_back(t.name + "/errors.png");
      // The identified sensor's Allan deviation with its fitted model (sim/sensors/identify.hpp).
      const std::string allan = shell_quote(python) + " " + shell_quote(allan_script) + " " +
                                shell_quote(dir + "/allan.csv") + " " +
                                shell_quote(dir + "/allan.png") + " --title " +
                                shell_quote(t.name + ": Allan deviation at rest");
      if (std::system(allan.c_str()) != 0)
        throw std::runtime_error("realism: the Allan plot of " + t.name + " failed: " + allan);
      plots.push_back(t.name + "/allan.png");
    }
  }

  std::string h =
      "<!doctype html><html><head><meta charset=\"utf-8\"><title>armtwin realism</title><style>"
      "body{font-family:sans-serif;max-width:1200px;margin:auto;padding:1em;color:#222}"
      "table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #bbb;"
      "padding:3px 6px}th{background:#eee}td.num{text-align:right;font-family:monospace}"
      ".miss{background:#fde2e2}.ok{background:#e2f5e2}img{max-width:100%}</style></head><body>";
  h += "<h1>Realism: the rig's synthetic twin of each recording beside the recording</h1>";
  h += "<p>Each trial's reference trajectory drives the identified sensor's chip models with the "
       "fitted disturbance of its category; the same filters run on the real and the synthetic "
       "data and are scored alike (BROAD rule). Ratio = synthetic mean / real, total RMS. Goal: "
       "undisturbed trials' benchmark-Mahony ratio within [0.8, 1.25], disturbed within "
       "[0.67, 1.5]. " +
       std::to_string(o.seeds) + " seeds. docs/realism.md explains each step.</p>";
  h += table_head("Errors", {"trial", "category", "filter", "real total / heading / incl. [deg]",
                             "synthetic total (mean ± std) / heading / incl. [deg]", "ratio"});
  for (const auto& t : trials)
    for (const auto& f : t.filters) {
      const bool gated = f.key == "benchmark_mahony";
      h += "<tr><td>" + t.name + "</td><td>" + category_name(t.category) + "</td><td>" + f.label +
           "</td><td class=num>" + fmt("%.2f", f.real.total_deg) + " / " +
           fmt("%.2f", f.real.heading_deg) + " / " + fmt("%.2f", f.real.inclination_deg) +
           "</td><td class=num>" + fmt("%.2f", f.synthetic.mean.total_deg) + " ± " +
           fmt("%.2f", f.synthetic.stddev.total_deg) + " / " +
           fmt("%.2f", f.synthetic.mean.heading_deg) + " / " +
           fmt("%.2f", f.synthetic.mean.inclination_deg) + "</td><td class=\"num " +
           (gated ? (within_goal(t, f) ? "ok" : "miss") : "") + "\">" + fmt("%.2f", f.ratio_total) +
           (verdicts_agree(f) ? "" : " (verdicts differ)") + "</td></tr>";
    }
  h += "</table>" + table_head("The truth: derived from the reference against the IMU",
                               {"trial", "clock offset [ms]", "gyro residual RMS x/y/z [deg/s]",
                                "gyro signal RMS [deg/s]", "accel residual RMS x/y/z [m/s²]",
                                "dynamic accel RMS [m/s²]"});
  for (const auto& t : trials) {
    const auto& d = t.derivation;
    const Eigen::Vector3d g = d.gyro_rms_rad_s * kRadToDeg;
    h += "<tr><td>" + t.name + "</td><td class=num>" + fmt("%.2f", d.clock_offset_s * 1e3) +
         "</td><td class=num>" + xyz_text(g) + "</td><td class=num>" +
         fmt("%.1f", d.gyro_signal_rms_rad_s * kRadToDeg) + "</td><td class=num>" +
         xyz_text(d.accel_rms_mps2) + "</td><td class=num>" +
         fmt("%.2f", d.accel_dynamic_rms_mps2) + "</td></tr>";
  }
  h += "</table>" + table_head("Identified sensor and fitted disturbances",
                               {"trial", "gyro noise [deg/s/√Hz]", "accel noise [m/s²/√Hz]",
                                "mag noise [µT]", "field norm [µT], dip [deg]",
                                "room field fit residual [µT]", "fitted disturbance"});
  for (const auto& t : trials) {
    const auto& s = t.sensor;
    const auto& df = t.disturbance;
    std::string dist = "none";
    if (df.dipole)
      dist = "dipole at (" + fmt("%.2f", df.dipole->p_W.x()) + ", " +
             fmt("%.2f", df.dipole->p_W.y()) + ", " + fmt("%.2f", df.dipole->p_W.z()) +
             ") m, |m| " + fmt("%.3f", df.dipole->moment_W.norm()) + " A·m², residual " +
             fmt("%.2f", df.dipole->residual_rms_uT) + " µT (room alone " +
             fmt("%.2f", df.dipole->residual_rms_without_uT) + ")";
    if (df.unexplained_dipole)
      dist = "no dipole found: the best one (|m| " +
             fmt("%.3f", df.unexplained_dipole->moment_W.norm()) + " A·m²) takes the residual " +
             "only from " + fmt("%.2f", df.unexplained_dipole->residual_rms_without_uT) + " to " +
             fmt("%.2f", df.unexplained_dipole->residual_rms_uT) + " µT; the room model stands in";
    if (df.attached_magnet)
      dist = "hard iron |b| " + fmt("%.1f", df.attached_magnet->hard_iron_S_uT.norm()) +
             " µT, residual " + fmt("%.2f", df.attached_magnet->residual_rms_uT) + " µT";
    if (df.taps)
      dist = std::to_string(df.taps->taps) + " taps, " + fmt("%.2f", df.taps->rate_hz) +
             " Hz, peak " + fmt("%.1f", df.taps->peak_accel_mps2) + " m/s², " +
             fmt("%.1f", df.taps->duration_s * 1e3) + " ms";
    if (df.vibration)
      dist = fmt("%.2f", df.vibration->frequency_hz) + " Hz, " +
             fmt("%.2f", df.vibration->accel_amplitude_mps2) + " m/s²";
    h += "<tr><td>" + t.name + "</td><td class=num>" +
         fmt("%.4f", s.gyro.noise_density.norm() / std::sqrt(3.0) * kRadToDeg) +
         "</td><td class=num>" + fmt("%.4f", s.accel.noise_density.norm() / std::sqrt(3.0)) +
         "</td><td class=num>" + fmt("%.3f", s.mag_noise_uT) + "</td><td class=num>" +
         fmt("%.1f", s.field_norm_uT) + ", " + fmt("%.1f", s.field_dip_rad * kRadToDeg) +
         "</td><td class=num>" + fmt("%.2f", df.field.residual_rms_uT) + "</td><td>" + dist +
         "</td></tr>";
  }
  h += "</table>";
  if (!plots.empty()) {
    h += "<h2>Error traces (real solid, synthetic seed 0 dashed) and each identified sensor's "
         "Allan deviation with its fit</h2>";
    for (const auto& p : plots) h += "<p><img src=\"" + p + "\" alt=\"" + p + "\"></p>";
  }
  h += "<p>Data: BROAD (Laidig, Caruso, Cereatti, Seel, Data 6(7):72, 2021), CC BY 4.0.</p>";
  h += "</body></html>\n";
  sim::io::write_file_atomically(out + "/index.html", h);
}

}  // namespace armtwin::experiments::realism
