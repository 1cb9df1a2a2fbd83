#include "experiments/runner/runner.hpp"

#include "sim/io/text_io.hpp"
#include "sim/truth/truth_generator.hpp"
#include "sim/truth/truth_io.hpp"
#include "sim/world/disturbances.hpp"

#include "fusion/quaternion.hpp"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

namespace armtwin::experiments {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
}  // namespace

Eigen::Quaterniond from_rpy(const float rpy[3]) {
  // The fusion's own z-y-x formula in double (= Rz(yaw) Ry(pitch) Rx(roll)), so the tuner's SIMD
  // lanes reproduce the scoring bit for bit (experiments/tuning/lanes).
  const fusion::Quat<double> q = fusion::fromEuler(fusion::EulerAngles<double>{
      static_cast<double>(rpy[0]), static_cast<double>(rpy[1]), static_cast<double>(rpy[2])});
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z);
}

nlohmann::json stats_deg(const RunningStats& s) {
  return {{"mean_deg", s.mean() * kRadToDeg},
          {"rms_deg", s.rms() * kRadToDeg},
          {"max_deg", s.max_abs() * kRadToDeg},
          {"std_deg", s.stddev() * kRadToDeg},
          {"samples", s.count()}};
}

namespace {

// Follows the rig's commanded angle and scores each estimate's response to every move. A move
// is a run of command changes; it is over once the command has held for kHoldS (a stepper's first
// microsteps come tens of ms apart, so a shorter hold would split one move). The response is
// scored from the move's last microstep to the start of the next move.
class RigMoveTracker {
 public:
  static constexpr double kHoldS = 0.2;

  explicit RigMoveTracker(double band) : band_(band) {}

  void add(double t, double cmd, double q_true, const std::array<std::array<double, 2>, 2>& est) {
    const bool changed = have_prev_ && cmd != prev_cmd_;
    if (changed && !in_move_) {
      finish_window();
      in_move_ = true;
      cur_ = RigMove{};
      cur_.t_start_s = t;
      cur_.from_rad = prev_cmd_;
      est0_ = est_prev_;
      clear_buffers();
    }
    if (changed) {
      last_change_t_ = t;
      cur_.to_rad = cmd;
    }
    if (in_move_) {
      buf_t_.push_back(t);
      buf_truth_.push_back(q_true);
      for (int n = 0; n < 2; ++n)
        for (int m = 0; m < 2; ++m)
          buf_[n][m].push_back(cur_.from_rad + wrap_pi(est[n][m] - est0_[n][m]));
      if (!changed && t - last_change_t_ >= kHoldS) {
        in_move_ = false;
        in_window_ = true;
        cur_.t_end_s = last_change_t_;
      }
    } else if (in_window_) {
      buf_t_.push_back(t);
      buf_truth_.push_back(q_true);
      for (int n = 0; n < 2; ++n)
        for (int m = 0; m < 2; ++m)
          buf_[n][m].push_back(cur_.from_rad + wrap_pi(est[n][m] - est0_[n][m]));
    }
    prev_cmd_ = cmd;
    have_prev_ = true;
    est_prev_ = est;
  }

  std::vector<RigMove> finish() {
    if (in_move_) {  // the run ended inside a move's hold: score what there is
      in_move_ = false;
      in_window_ = true;
      cur_.t_end_s = last_change_t_;
    }
    finish_window();
    return moves_;
  }

 private:
  void clear_buffers() {
    buf_t_.clear();
    buf_truth_.clear();
    for (auto& n : buf_)
      for (auto& m : n) m.clear();
  }

  void finish_window() {
    if (!in_window_) return;
    in_window_ = false;
    size_t first = 0;
    while (first < buf_t_.size() && buf_t_[first] < cur_.t_end_s) ++first;
    const double dir = cur_.to_rad >= cur_.from_rad ? 1.0 : -1.0;
    double truth_max = 0.0;
    for (size_t i = first; i < buf_t_.size(); ++i)
      truth_max = std::max(truth_max, dir * (buf_truth_[i] - cur_.to_rad));
    cur_.truth_overshoot_rad = truth_max;
    const std::vector<double> t(buf_t_.begin() + static_cast<std::ptrdiff_t>(first), buf_t_.end());
    for (int n = 0; n < 2; ++n)
      for (int m = 0; m < 2; ++m) {
        const auto& b = buf_[n][m];
        const std::vector<double> a(b.begin() + static_cast<std::ptrdiff_t>(first), b.end());
        cur_.est[n][m] = step_response(t, a, cur_.from_rad, cur_.to_rad, band_);
      }
    moves_.push_back(cur_);
  }

  double band_;
  bool have_prev_ = false, in_move_ = false, in_window_ = false;
  double prev_cmd_ = 0.0, last_change_t_ = 0.0;
  std::array<std::array<double, 2>, 2> est_prev_{}, est0_{};
  RigMove cur_;
  std::vector<double> buf_t_, buf_truth_;
  std::array<std::array<std::vector<double>, 2>, 2> buf_;
  std::vector<RigMove> moves_;
};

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
                                             {"settled", r.settled},
                                             {"settling_time_s", r.settling_time_s}};
        }
      moves.push_back(o);
    }
  }
  j["link"] = {{"host_frames", host_frames},
               {"host_frames_lost", host_frames_lost},
               {"host_crc_errors", host_crc_errors}};
  j["wall_s"] = wall_s;
  return j;
}

RunResult run_scenario(const Scenario& sc, const RunConfig& rc, const RunOutputs& out) {
  const auto wall0 = std::chrono::steady_clock::now();
  sim::TruthGenerator gen(sc.truth);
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
    std::filesystem::create_directories(out.dir);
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

  // The chips see the truth plus the scenario's disturbances; the estimate is scored against the
  // undisturbed truth `s`.
  std::optional<sim::world::DisturbanceModel> world;
  if (sc.disturbances.any()) world.emplace(sc.disturbances, sc.seed);
  sim::TruthSample seen;

  const int64_t total = gen.total_samples();
  sim::TruthSample s;
  int64_t k = 0;
  int last_pct = -1;
  while (gen.next(s)) {
    if (world) {
      seen = s;
      for (int n = 0; n < sim::kNodeCount; ++n)
        world->apply(n, s.t_ns, seen.node[static_cast<size_t>(n)]);
    }
    system.step(world ? seen : s);
    const double t = static_cast<double>(s.t_ns) * 1e-9;
    const bool in_window = rc.window.contains(t);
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
      if (core.phase() != firmware::node::NodePhase::kRunning || !o.updated) {
        all_running = false;
        continue;
      }
      const Eigen::Quaterniond q_est[2] = {Eigen::Quaterniond(o.q_mahony_WS[0], o.q_mahony_WS[1],
                                                              o.q_mahony_WS[2], o.q_mahony_WS[3]),
                                           from_rpy(o.rpy_ekf)};
      const float* rpy[2] = {o.rpy_mahony, o.rpy_ekf};
      q_out[0][n] = q_est[0];
      q_out[1][n] = q_est[1];
      for (int m = 0; m < 2; ++m) {
        for (int a = 0; a < 3; ++a) {
          if (m == 0)
            rpy_before[n][a] = rpy[m][a];
          else
            rpy_after[n][a] = rpy[m][a];
        }
        if (r.rig_axis >= 0) axis_est[n][m] = rpy[m][r.rig_axis];
        if (!in_window) continue;
        NodeScore& ns = r.node[n][m];
        for (int a = 0; a < 3; ++a) {
          const double e = wrap_pi(static_cast<double>(rpy[m][a]) - truth.rpy[a]);
          ns.rpy[a].add(e);
          ns.drift[a].add(t, e);
        }
        const AttitudeError ae = attitude_error(q_est[m], truth.q_WS);
        ns.total.add(ae.total_rad);
        ns.heading.add(ae.heading_rad);
        ns.inclination.add(ae.inclination_rad);
      }
    }
    double elbow_paper = std::nan(""), elbow_rel = std::nan("");
    if (all_running) {
      if (in_window) ++r.scored_samples;
      if (rig) moves.add(t, gen.rig_command_rad(), s.q_joint[0], axis_est);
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
  for (const auto& f : system.take_host_frames()) (void)f;
  const auto& link = system.host_link();
  r.host_frames = link.frames;
  r.host_frames_lost = link.lost;
  r.host_crc_errors = link.crc_errors;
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
