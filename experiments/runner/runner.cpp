#include "experiments/runner/runner.hpp"

#include "sim/io/text_io.hpp"
#include "sim/truth/truth_generator.hpp"
#include "sim/truth/truth_io.hpp"
#include "sim/world/disturbances.hpp"
#include "sim/world/sensed_world.hpp"

#include "fusion/quaternion.hpp"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <sstream>
#include <variant>

namespace armtwin::experiments {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}  // namespace

nlohmann::json stats_deg(const RunningStats& s) {
  return {{"mean_deg", s.mean() * kRadToDeg},
          {"rms_deg", s.rms() * kRadToDeg},
          {"max_deg", s.max_abs() * kRadToDeg},
          {"std_deg", s.stddev() * kRadToDeg},
          {"samples", s.count()}};
}

namespace {

// The nodes lie on the table for [wear] table_time; being lifted while still calibrating would
// calibrate on the move, so that is an error of the scenario.
void throw_if_calibrating_at_donning(const Scenario& sc,
                                     const firmware::host::SimulatedSystem& system,
                                     int64_t t_ns) {
  for (int n = 0; n < sim::kNodeCount; ++n) {
    if (system.core(static_cast<sim::Node>(n)).phase() == firmware::node::NodePhase::kRunning)
      continue;
    const bool given = sc.source.at_path("wear.table_time").node() != nullptr;
    const toml::node* key =
        given ? sc.source.at_path("wear.table_time").node() : sc.source.at_path("wear").node();
    const int line = key ? static_cast<int>(key->source().begin.line) : 0;
    const int column = key ? static_cast<int>(key->source().begin.column) : 0;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the %s node is still booting or calibrating when donning starts at %.6g s; "
                  "table_time must cover the boot and the [fusion] calibration period",
                  n == 0 ? "upper arm" : "forearm", static_cast<double>(t_ns) * 1e-9);
    throw ScenarioError(sc.path, line, column, given ? "wear.table_time" : "wear", buf);
  }
}

void progress_bar(double frac, const std::string& name) {
  const int width = 40;
  const int filled = static_cast<int>(frac * width);
  std::fprintf(stderr, "\r%-22s [%.*s%*s] %3d%%", name.c_str(), filled,
               "########################################", width - filled, "",
               static_cast<int>(frac * 100));
  if (frac >= 1.0) std::fputc('\n', stderr);
}

}  // namespace

std::string project_revision() {
  const std::string cmd =
      std::string("git -C '") + ARMTWIN_SOURCE_DIR + "' describe --always --dirty 2>/dev/null";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "unknown";
  char buf[128] = {};
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  pclose(p);
  std::string s = got ? buf : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s.empty() ? "unknown" : s;
}

nlohmann::json RunResult::to_json() const {
  nlohmann::json j;
  j["scenario"] = name;
  j["seed"] = seed;
  j["algorithm"] = algorithm;
  j["duration_s"] = duration_s;
  j["scored_samples"] = scored_samples;
  j["window_s"] = {std::isfinite(window.t_begin_s) ? window.t_begin_s : 0.0,
                   std::isfinite(window.t_end_s) ? window.t_end_s : duration_s};
  for (int n = 0; n < 2; ++n) {
    for (int m = 0; m < 2; ++m) {
      const NodeScore& s = node[n][m];
      auto& o = j["nodes"][kNodeKeys[n]][kMethodKeys[m]];
      for (int a = 0; a < 3; ++a) {
        o[kAngleKeys[a]] = stats_deg(s.rpy[a]);
        o[kAngleKeys[a]]["drift_deg_per_min"] = s.drift[a].slope_per_s() * kRadToDeg * 60.0;
      }
      o["total"] = stats_deg(s.total);
      o["heading"] = stats_deg(s.heading);
      o["inclination"] = stats_deg(s.inclination);
    }
  }
  for (int n = 0; n < 2; ++n) j["truth"][kNodeKeys[n]]["pitch"] = stats_deg(truth_pitch[n]);
  if (joints_scored) {
    const char* ways[2] = {"paper", "relative"};
    const char* joints[2] = {"elbow_flexion", "forearm_pronation"};
    for (int w = 0; w < 2; ++w)
      for (int k = 0; k < 2; ++k) j["joints"][ways[w]][joints[k]] = stats_deg(joint[w][k]);
  }
  if (rig_axis >= 0) {
    j["rig"]["angle"] = kAngleKeys[rig_axis];
    auto& moves = j["rig"]["moves"];
    moves = nlohmann::json::array();
    for (const auto& mv : rig_moves) {
      nlohmann::json o = {{"t_start_s", mv.t_start_s},
                          {"t_end_s", mv.t_end_s},
                          {"from_deg", mv.from_rad * kRadToDeg},
                          {"to_deg", mv.to_rad * kRadToDeg},
                          {"truth_overshoot_deg", mv.truth_overshoot_rad * kRadToDeg}};
      for (int n = 0; n < 2; ++n)
        for (int m = 0; m < 2; ++m) {
          const auto& r = mv.est[n][m];
          o[kNodeKeys[n]][kMethodKeys[m]] = {{"overshoot_deg", r.overshoot_rad * kRadToDeg},
                                             {"offset_deg", r.offset_rad * kRadToDeg},
                                             {"settled_deg", r.settled_rad * kRadToDeg},
                                             {"settled", r.settled},
                                             {"settling_time_s", r.settling_time_s}};
        }
      moves.push_back(o);
    }
    // Over the moves, per node and method: mean and worst overshoot, mean |offset| and the
    // offset of largest magnitude (signed).
    for (int n = 0; n < 2; ++n)
      for (int m = 0; m < 2; ++m) {
        const RigMoveSummary su = summarize_rig_moves(rig_moves, n, m);
        j["rig"]["summary"][kNodeKeys[n]][kMethodKeys[m]] = {
            {"overshoot_mean_deg", su.overshoot_mean_rad * kRadToDeg},
            {"overshoot_max_deg", su.overshoot_max_rad * kRadToDeg},
            {"offset_mean_abs_deg", su.offset_mean_abs_rad * kRadToDeg},
            {"offset_worst_deg", su.offset_worst_rad * kRadToDeg},
            {"moves", rig_moves.size()}};
      }
  }
  j["link"] = {{"host_frames", host_frames},
               {"host_frames_lost", host_frames_lost},
               {"host_crc_errors", host_crc_errors}};
  if (worn)
    for (int n = 0; n < 2; ++n)
      j["wear"][kNodeKeys[n]]["misalignment_deg"] = {misalignment_rpy_rad[n][0] * kRadToDeg,
                                                      misalignment_rpy_rad[n][1] * kRadToDeg,
                                                      misalignment_rpy_rad[n][2] * kRadToDeg};
  j["clocks"] = {{"master_ppm", clock_ppm[0]},
                 {"slave_ppm", clock_ppm[1]},
                 {"sync_rate_hz", sync_every_ticks ? 1000.0 / sync_every_ticks : 0.0},
                 {"skew_mean_us", clock_skew_us.mean()},
                 {"skew_rms_us", clock_skew_us.rms()},
                 {"skew_max_us", clock_skew_us.max_abs()},
                 {"samples", clock_skew_us.count()}};
  faults.add_to(j);
  j["wall_s"] = wall_s;
  return j;
}

RecordedTruth record_truth(const sim::TruthConfig& config) {
  sim::TruthGenerator gen(config);
  RecordedTruth r;
  r.joint_names = gen.joint_names();
  const bool rig = config.scene == sim::SceneKind::kRig;
  r.samples.reserve(static_cast<size_t>(gen.total_samples()));
  if (rig) r.rig_command_rad.reserve(static_cast<size_t>(gen.total_samples()));
  sim::TruthSample s;  // one sample filled in turn, as a run fills it
  while (gen.next(s)) {
    r.samples.push_back(s);
    if (rig) r.rig_command_rad.push_back(gen.rig_command_rad());
  }
  return r;
}

std::string truth_key(const Scenario& sc) {
  // What the scenario reader builds sc.truth from (experiments/scenario/scenario.cpp).
  toml::table key;
  auto copy = [&](const char* name, const toml::node* n) {
    if (n) n->visit([&](const auto& v) { key.insert_or_assign(name, v); });
  };
  copy("truth", sc.source.get("truth"));
  copy("motion", sc.source.get("motion"));
  copy("duration", sc.source.at_path("scenario.duration").node());
  key.insert("model_file", sc.truth.arm_urdf_path);
  if (const auto* m = std::get_if<sim::SmoothRandom>(&sc.truth.motion))
    key.insert("motion_seed", static_cast<int64_t>(m->seed));
  std::ostringstream os;
  os << key;
  return os.str();
}

namespace {

bool truth_is_finite(const sim::TruthSample& s) {
  for (const auto& n : s.node)
    if (!n.q_WS.coeffs().allFinite() || !n.f_S.allFinite() || !n.omega_S.allFinite()) return false;
  for (int j = 0; j < s.joint_count; ++j)
    if (!std::isfinite(s.q_joint[static_cast<size_t>(j)])) return false;
  return true;
}

std::string format_seconds(double t_s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f s", t_s);
  return b;
}

// A run's truth: generated as it goes, or replayed from a recording of the same TruthConfig.
class TruthSource {
 public:
  TruthSource(const sim::TruthConfig& config, const RecordedTruth* recorded)
      : recorded_(recorded) {
    if (!recorded_) live_.emplace(config);
  }
  const std::vector<std::string>& joint_names() const {
    return recorded_ ? recorded_->joint_names : live_->joint_names();
  }
  int64_t total_samples() const {
    return recorded_ ? static_cast<int64_t>(recorded_->samples.size()) : live_->total_samples();
  }
  bool next(sim::TruthSample& s) {
    if (!recorded_) return live_->next(s);
    if (k_ >= recorded_->samples.size()) return false;
    s = recorded_->samples[k_++];
    return true;
  }
  double rig_command_rad() const {
    if (!recorded_) return live_->rig_command_rad();
    return k_ > 0 && k_ <= recorded_->rig_command_rad.size() ? recorded_->rig_command_rad[k_ - 1]
                                                             : 0.0;
  }

 private:
  const RecordedTruth* recorded_;
  std::optional<sim::TruthGenerator> live_;
  size_t k_ = 0;
};

}  // namespace

RunResult run_scenario(const Scenario& sc, const RunConfig& rc, const RunOutputs& out,
                       const RecordedTruth* truth) {
  const auto wall0 = std::chrono::steady_clock::now();
  TruthSource gen(sc.truth, truth);
  firmware::host::SimulatedSystem system(rc.system);

  RunResult r;
  r.name = sc.name;
  r.seed = sc.seed;
  r.algorithm = fusion::algorithmName(rc.system.node[0].firmware.algorithm);
  r.window = rc.window;
  const auto& names = gen.joint_names();
  auto index_of = [&](const char* j) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == j) return static_cast<int>(i);
    return -1;
  };
  const int i_elbow = index_of("elbow_flexion");
  const int i_pron = index_of("forearm_pronation");
  const bool rig = sc.truth.scene == sim::SceneKind::kRig;
  if (rig) r.rig_axis = static_cast<int>(sc.truth.rig.axis);
  RigMoveTracker moves(rc.settle_band_rad);

  std::optional<sim::io::AtomicFile> series;
  std::optional<sim::TruthCsvWriter> truth_csv;  // decimated like series.csv
  if (!out.dir.empty()) {
    sim::io::prepare_output_dir(out.dir);  // also removes a killed run's temporary files
    series.emplace(out.dir + "/series.csv");
    std::fputs("t_s", series->get());
    for (const char* n : {"ua", "fa"})
      for (const char* what : {"true", "before", "after"})
        for (const char* a : kAngleKeys) std::fprintf(series->get(), ",%s_%s_%s_deg", n, what, a);
    std::fputs(",elbow_true_deg,elbow_paper_deg,elbow_relative_deg", series->get());
    // The estimates as quaternions too, in the render job's estimate layout (sim/render).
    for (const char* m : kMethodKeys)
      for (const char* n : {"ua", "fa"})
        for (const char* c : {"qw", "qx", "qy", "qz"})
          std::fprintf(series->get(), ",%s_%s_%s", m, n, c);
    std::fputs("\n", series->get());
    truth_csv.emplace(out.dir + "/truth.csv", gen.joint_names());
  }

  // The chips see the worn node's truth plus the scenario's disturbances; the estimate is scored
  // against the bone's undisturbed truth `s`, from the time the nodes are worn.
  sim::world::SensedWorld world(sc.wear, sc.disturbances, sc.seed);
  if (const sim::world::WearModel* wear = world.wear()) {
    r.worn = true;
    for (int n = 0; n < 2; ++n)
      for (int a = 0; a < 3; ++a) r.misalignment_rpy_rad[n][a] = wear->misalignment_rpy_rad(n)[a];
  }
  const double worn_from_s = world.worn_from_s();
  int64_t don_ns = world.don_ns();

  const int64_t total = gen.total_samples();
  sim::TruthSample s;
  int64_t k = 0;
  int last_pct = -1;
  std::array<int64_t, 2> attitude_samples{};  // per node: ticks with an estimate
  double nonfinite_truth_s = -1;  // first time the truth (the physics) was not finite
  while (gen.next(s)) {
    if (nonfinite_truth_s < 0 && !truth_is_finite(s))
      nonfinite_truth_s = static_cast<double>(s.t_ns) * 1e-9;
    const sim::TruthSample& seen = world.sensed(s);
    // Donning moves the nodes: their calibration must be over by then.
    if (don_ns >= 0 && s.t_ns >= don_ns) {
      throw_if_calibrating_at_donning(sc, system, s.t_ns);
      don_ns = -1;
    }
    system.step(seen);
    // The runner scores the nodes' own outputs; the host frames count only through the link's
    // counters, so they are dropped as they arrive (memory stays flat in the run's length).
    system.take_host_frames();
    if (out.on_tick) out.on_tick(TickView{s, system, rig ? gen.rig_command_rad() : 0.0});
    const double t = static_cast<double>(s.t_ns) * 1e-9;
    const bool in_window = rc.window.contains(t) && t >= worn_from_s;
    if (in_window && system.slave_clock_skew().valid)
      r.clock_skew_us.add(system.slave_clock_skew().skew_us);
    std::array<std::array<double, 2>, 2> axis_est{};
    std::array<std::array<float, 3>, 2> rpy_before{}, rpy_after{};
    // [method][node]; NaN until the node runs (Eigen leaves a default quaternion uninitialised).
    const Eigen::Quaterniond q_nan(std::nan(""), std::nan(""), std::nan(""), std::nan(""));
    std::array<std::array<Eigen::Quaterniond, 2>, 2> q_out{{{q_nan, q_nan}, {q_nan, q_nan}}};
    bool all_running = true;
    for (int n = 0; n < 2; ++n) {
      const auto& core = system.core(static_cast<sim::Node>(n));
      const auto& o = core.output();
      const auto& truth = s.node[static_cast<size_t>(n)];
      // The tick calibration ends on runs no fusion update (its outputs are still the defaults):
      // a node counts from its first update on.
      // Scored: every tick with a valid estimate, a held one (no usable IMU sample this tick)
      // included, as that is what the node shows; a filter not yet started has none.
      if (core.phase() != firmware::node::NodePhase::kRunning || !o.valid) {
        all_running = false;
        continue;
      }
      ++attitude_samples[n];
      const Eigen::Quaterniond q_est[2] = {Eigen::Quaterniond(o.q_before_WS[0], o.q_before_WS[1],
                                                              o.q_before_WS[2], o.q_before_WS[3]),
                                           from_rpy(o.rpy_after)};
      const float* rpy[2] = {o.rpy_before, o.rpy_after};
      q_out[0][n] = q_est[0];
      q_out[1][n] = q_est[1];
      if (in_window) r.truth_pitch[n].add(truth.rpy[1]);
      for (int m = 0; m < 2; ++m) {
        for (int a = 0; a < 3; ++a) {
          if (m == 0)
            rpy_before[n][a] = rpy[m][a];
          else
            rpy_after[n][a] = rpy[m][a];
        }
        if (r.rig_axis >= 0) axis_est[n][m] = rpy[m][r.rig_axis];
        if (!in_window) continue;
        score_tick(r.node[n][m], t, rpy[m], q_est[m], truth.rpy.data(), truth.q_WS);
      }
    }
    double elbow_paper = std::nan(""), elbow_rel = std::nan("");
    if (all_running) {
      if (in_window) ++r.scored_samples;
      if (rig)
        moves.add(t, gen.rig_command_rad(), s.q_joint[0],
                  {s.node[0].rpy[r.rig_axis], s.node[1].rpy[r.rig_axis]}, axis_est);
      if (i_elbow >= 0 && i_pron >= 0 &&
          system.master().phase() == firmware::node::MasterPhase::kRunning) {
        // Elbow flexion turns the forearm about -y of the upper arm; pronation about its x.
        const auto& ja = system.master().joint();
        elbow_paper = -ja.paper_rad[1];
        elbow_rel = -ja.relative_rad[1];
        if (in_window) {
          r.joints_scored = true;
          r.joint[0][0].add(wrap_pi(elbow_paper - s.q_joint[i_elbow]));
          r.joint[0][1].add(wrap_pi(ja.paper_rad[0] - s.q_joint[i_pron]));
          r.joint[1][0].add(wrap_pi(elbow_rel - s.q_joint[i_elbow]));
          r.joint[1][1].add(wrap_pi(ja.relative_rad[0] - s.q_joint[i_pron]));
        }
      }
    }
    if (series && k % out.series_every == 0) {
      std::FILE* f = series->get();
      std::fprintf(f, "%.3f", t);
      for (int n = 0; n < 2; ++n) {
        for (int a = 0; a < 3; ++a) std::fprintf(f, ",%.5f", s.node[n].rpy[a] * kRadToDeg);
        for (int a = 0; a < 3; ++a)
          std::fprintf(f, ",%.5f", all_running ? rpy_before[n][a] * kRadToDeg : std::nan(""));
        for (int a = 0; a < 3; ++a)
          std::fprintf(f, ",%.5f", all_running ? rpy_after[n][a] * kRadToDeg : std::nan(""));
      }
      std::fprintf(f, ",%.5f,%.5f,%.5f",
                   i_elbow >= 0 ? s.q_joint[i_elbow] * kRadToDeg : std::nan(""),
                   elbow_paper * kRadToDeg, elbow_rel * kRadToDeg);
      for (int m = 0; m < 2; ++m)
        for (int n = 0; n < 2; ++n) {
          const Eigen::Quaterniond& q = q_out[m][n];
          std::fprintf(f, ",%.7f,%.7f,%.7f,%.7f", q.w(), q.x(), q.y(), q.z());
        }
      std::fputc('\n', f);
      truth_csv->write(s);
    }
    ++k;
    if (out.progress && total > 0) {
      const int pct = static_cast<int>(100 * k / total);
      if (pct != last_pct)
        progress_bar(static_cast<double>(k) / static_cast<double>(total), sc.name);
      last_pct = pct;
    }
  }
  r.duration_s = static_cast<double>(k) / sc.truth.rate_hz;
  r.rig_moves = moves.finish();
  const auto& link = system.host_link();
  r.host_frames = link.frames;
  r.host_frames_lost = link.lost;
  r.host_crc_errors = link.crc_errors;
  for (int n = 0; n < 2; ++n)
    r.clock_ppm[n] = system.clock(static_cast<sim::Node>(n)).initial_error_ppm();
  r.sync_every_ticks = rc.system.slave.sync_every_ticks;
  r.faults = collect_fault_summary(system, rc.system, attitude_samples);
  // Errors against a non-finite truth, or over no sample, would read as a perfect score.
  if (nonfinite_truth_s >= 0)
    r.faults.failures.push_back("the simulated truth became non-finite at t = " +
                                format_seconds(nonfinite_truth_s) +
                                " (the physics diverged): nothing after it can be scored");
  if (r.scored_samples == 0 && !r.faults.failed())
    r.faults.failures.emplace_back(
        "no sample was scored: the nodes never ran together inside the scoring window");
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  if (!out.dir.empty()) {
    series->commit();
    truth_csv->commit();
    nlohmann::json j = r.to_json();
    j["revision"] = out.revision.empty() ? project_revision() : out.revision;
    j["scenario_file"] = sc.path;
    sim::io::write_file_atomically(out.dir + "/metrics.json", j.dump(2) + "\n");
    sim::io::copy_file_atomically(sc.path, out.dir + "/scenario.toml");
  }
  return r;
}

}  // namespace armtwin::experiments
