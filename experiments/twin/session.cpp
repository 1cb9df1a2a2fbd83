#include "experiments/twin/session.hpp"

#include "experiments/scenario/scenario.hpp"
#include "experiments/twin/arm_mirror.hpp"
#include "experiments/twin/truth_match.hpp"
#include "sim/io/data_dir.hpp"
#include "sim/io/text_io.hpp"
#include "sim/truth/truth_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <ctime>
#include <filesystem>

namespace armtwin::experiments::twin {

namespace fs = std::filesystem;

Session::Session(const SessionParams& params, LiveFeed* feed)
    : params_(params),
      feed_(feed),
      ingest_([this](const TwinSample& s) { accept(s); }, params.ingest) {
  // The truth first, every row of it: a bad file stops the session before anything is written.
  if (!params_.truth_csv.empty()) {
    TruthMatcher::check_file(params_.truth_csv);
    truth_ = std::make_unique<TruthMatcher>(params_.truth_csv, kTruthMatchS);
  }
  if (!params_.out_dir.empty()) {
    sim::io::prepare_output_dir(params_.out_dir);
    raw_.emplace((fs::path(params_.out_dir) / kRawLogFile).string());
    frames_.emplace((fs::path(params_.out_dir) / kFramesFile).string());
  }
  if (feed_) feed_->set_source(params_.source);
}

Session::~Session() = default;  // the raw log keeps what it has (RawLogWriter's destructor)

void Session::on_bytes(const uint8_t* data, std::size_t n, int64_t rx_ns) {
  last_rx_ns_ = rx_ns;
  if (raw_) raw_->append(data, n, rx_ns);  // first: whatever happens next, the bytes are kept
  ingest_.push(data, n, rx_ns);
  // The counters go to the viewer ten times a second, not per frame.
  if (feed_ && rx_ns - last_counters_ns_ >= 100'000'000) {
    feed_->set_counters(ingest_.counters());
    last_counters_ns_ = rx_ns;
  }
}

void Session::accept(const TwinSample& s) {
  if (frames_) frames_->write(s);
  const sim::TruthSample* truth = nullptr;
  try {
    if (truth_) truth = truth_->nearest(s.t_device_us * 1000);
  } catch (const std::exception& e) {
    // The file changed after it was checked: the recording goes on without the truth.
    truth_error_ = e.what();
    truth_.reset();
  }
  if (truth) ++frames_with_truth_;
  if (feed_ && truth) {
    const FrameTruth t = frame_truth(*truth, truth_->elbow_index(), truth_->pronation_index());
    feed_->publish(s, &t);
  } else if (feed_) {
    feed_->publish(s);
  }
  if (on_sample_) on_sample_(s);
}

std::string new_session_dir() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "out/twin/session-%Y%m%d-%H%M%S", &tm);
  std::string dir = buf;
  for (int i = 2; fs::exists(dir); ++i) dir = std::string(buf) + "-" + std::to_string(i);
  return dir;
}

nlohmann::json node_status_json(const IngestCounters& c) {
  nlohmann::json out = nlohmann::json::object();
  const char* names[2] = {"upper", "forearm"};
  for (int n = 0; n < 2; ++n) {
    const NodeStatus& st = c.node[n];
    nlohmann::json since = nlohmann::json::object();
    for (int i = 0; i < firmware::node::kHealthBitCount; ++i) {
      if (st.first_us[i] < 0) continue;
      since[firmware::node::health_bit_name(i)] = {
          {"first_s", static_cast<double>(st.first_us[i]) * 1e-6},
          {"last_s", static_cast<double>(st.last_us[i]) * 1e-6}};
    }
    out[names[n]] = {{"flags", status_flag_names(st.status)},
                     {"seen", status_flag_names(st.seen)},
                     {"status_word", st.status},
                     {"fault_events", st.fault_events},
                     {"resets", st.resets},
                     {"frames_flagged", st.frames_flagged},
                     {"frames_invalid", st.frames_invalid},
                     {"since", since}};
  }
  return out;
}

nlohmann::json stats_json(const IngestCounters& c, const std::string& source, uint64_t raw_bytes,
                          double duration_s) {
  nlohmann::json j;
  j["source"] = source;
  j["duration_s"] = duration_s;
  j["bytes"] = c.bytes;
  j["raw_log_bytes"] = raw_bytes;
  j["frames"] = {{"accepted", c.accepted}, {"decoded", c.link.frames},
                 {"lost", c.link.lost},    {"out_of_order", c.link.out_of_order},
                 {"rejected", c.rejected}, {"other_types", c.other_types}};
  j["errors"] = {{"crc", c.link.crc_errors},
                 {"bad_header", c.link.bad_header},
                 {"truncated", c.link.truncated},
                 {"garbage_bytes", c.link.garbage_bytes}};
  j["timing"] = {{"gaps", c.gaps},
                 {"longest_gap_ms", static_cast<double>(c.longest_gap_us) * 1e-3},
                 {"time_backwards", c.time_backwards}};
  j["node_status"] = node_status_json(c);
  return j;
}

IngestCounters Session::finish() {
  if (finished_) return ingest_.counters();
  finished_ = true;
  ingest_.finish();
  const IngestCounters c = ingest_.counters();
  if (feed_) {
    feed_->set_counters(c);
    feed_->set_running(false);
  }
  if (params_.out_dir.empty()) return c;
  const fs::path dir(params_.out_dir);
  raw_->close();
  frames_->commit();
  if (!params_.scenario_path.empty() &&
      fs::absolute(params_.scenario_path) != fs::absolute(dir / kScenarioFile)) {
    sim::io::copy_file_atomically(params_.scenario_path, (dir / kScenarioFile).string());
  }
  const MirrorCsvResult m =
      write_mirror_csv(params_.out_dir, params_.mirror_every, params_.align_heading);
  nlohmann::json stats =
      stats_json(c, params_.source, raw_->bytes(), static_cast<double>(last_rx_ns_) * 1e-9);
  if (params_.align_heading) stats["mirror"] = {{"heading_alignment_deg", m.heading_alignment_deg}};
  if (feed_) stats["delivery"] = delivery_json(feed_->status().delivery);
  if (!params_.truth_csv.empty()) {
    stats["truth"] = {{"file", params_.truth_csv}, {"frames_with_truth", frames_with_truth_}};
    if (!truth_error_.empty()) stats["truth"]["error"] = truth_error_;
  }
  sim::io::write_file_atomically((dir / kStatsFile).string(), stats.dump(2) + "\n");
  return c;
}

MirrorCsvResult write_mirror_csv(const std::string& dir_text, int every_n_frames,
                                 bool align_heading) {
  const fs::path dir(dir_text);
  models::SceneOptions scene;
  std::string urdf = sim::io::data_path("models/arm.urdf");
  if (fs::exists(dir / kScenarioFile)) {
    const Scenario sc = load_scenario((dir / kScenarioFile).string());
    if (sc.truth.scene == sim::SceneKind::kRig) return {};  // a rig has no arm to mirror
    scene = sc.truth.scene_options;
    if (!sc.truth.arm_urdf_path.empty()) urdf = sc.truth.arm_urdf_path;
  }
  const models::ArmModel arm = models::load_arm_urdf(urdf);
  ArmMirror mirror(arm, scene);
  std::vector<std::string> joints(models::kArmJointNames.begin(), models::kArmJointNames.end());
  sim::TruthCsvWriter out((dir / kMirrorFile).string(), joints);
  const auto frames = read_frames_csv((dir / kFramesFile).string());
  MirrorCsvResult result;
  Eigen::Quaterniond q_align = Eigen::Quaterniond::Identity();
  if (align_heading && !frames.empty()) {
    std::size_t k = 0;  // the zero pose is read kAlignAfterS into the stream (filters settled)
    while (k + 1 < frames.size() && frames[k].t_s < frames[0].t_s + kAlignAfterS) ++k;
    q_align = mirror.heading_alignment(frames[k].q_after_WS[0], frames[k].q_after_WS[1]);
    result.heading_alignment_deg = twin::heading_alignment_deg(q_align);
  }
  const auto step = static_cast<std::size_t>(std::max(every_n_frames, 1));
  for (std::size_t i = 0; i < frames.size(); i += step) {
    const RecordedFrame& f = frames[i];
    const MirrorSolution s = mirror.solve(q_align * f.q_after_WS[0], q_align * f.q_after_WS[1]);
    out.write(mirror.pose_sample(s, result.rows, static_cast<int64_t>(std::llround(f.t_s * 1e9))));
    ++result.rows;
  }
  out.commit();
  return result;
}

}  // namespace armtwin::experiments::twin
