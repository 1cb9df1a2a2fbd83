#include "sim/render/render_job.hpp"

#include "sim/io/text_io.hpp"

#include "sim/render/video_writer.hpp"
#include "sim/truth/truth_io.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <stdexcept>
#include <variant>

namespace armtwin::sim::render {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

std::vector<EstimateRow> read_estimate_csv(const std::string& path, const std::string& prefix) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  std::string line;
  if (!io::read_line(f.get(), line)) throw std::runtime_error(path + ":1: empty file, no header");
  const auto header = io::split_csv(line);
  const auto find = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  int t_col = find("t_ns");
  const bool seconds = t_col < 0;
  if (seconds) t_col = find("t_s");
  if (t_col < 0) throw std::runtime_error(path + ":1: no time column 't_ns' or 't_s'");
  int q_col[kNodeCount][4];
  const char* node[kNodeCount] = {"ua", "fa"};
  const char* comp[4] = {"qw", "qx", "qy", "qz"};
  for (int n = 0; n < kNodeCount; ++n)
    for (int c = 0; c < 4; ++c) {
      const std::string name = prefix + node[n] + "_" + comp[c];
      q_col[n][c] = find(name);
      if (q_col[n][c] < 0) throw std::runtime_error(path + ":1: no column '" + name + "'");
    }
  std::vector<EstimateRow> rows;
  std::vector<double> v(header.size());
  for (int64_t line_no = 2; io::read_line(f.get(), line); ++line_no) {
    if (line.empty()) continue;
    const auto cells = io::split_csv(line);
    const auto at = [&](int col) {
      if (col >= static_cast<int>(cells.size()))
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": only " +
                                 std::to_string(cells.size()) + " columns");
      double x = 0;
      const std::string& s = cells[col];
      const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size())
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": column '" + header[col] +
                                 "': not a number: '" + s + "'");
      return x;
    };
    EstimateRow r;
    const double t = at(t_col);
    r.t_ns = seconds ? std::llround(t * 1e9) : static_cast<int64_t>(std::llround(t));
    bool no_estimate = false;
    for (int n = 0; n < kNodeCount; ++n) {
      Eigen::Quaterniond q(at(q_col[n][0]), at(q_col[n][1]), at(q_col[n][2]), at(q_col[n][3]));
      // A run writes NaN while a node is still booting or calibrating: no ghost there.
      if (q.coeffs().array().isNaN().all()) {
        no_estimate = true;
        continue;
      }
      if (!(q.norm() > 0.5 && q.norm() < 1.5))
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + prefix + node[n] +
                                 "_q* is not a unit quaternion (norm " + std::to_string(q.norm()) +
                                 ")");
      r.q_WS[n] = q.normalized();
    }
    if (no_estimate) continue;
    if (!rows.empty() && r.t_ns < rows.back().t_ns)
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": time goes backwards");
    rows.push_back(r);
  }
  return rows;
}

const EstimateRow* estimate_at(const std::vector<EstimateRow>& rows, int64_t t_ns) {
  auto it = std::upper_bound(rows.begin(), rows.end(), t_ns,
                             [](int64_t t, const EstimateRow& r) { return t < r.t_ns; });
  return it == rows.begin() ? nullptr : &*(it - 1);
}

namespace {

// The arm or the rig view, chosen by the truth file's joints.
class AnyView {
 public:
  AnyView(const RenderJob& job, const std::vector<std::string>& joints) {
    if (joints.size() == 1 && joints[0] == models::kRigJoint) {
      view_.emplace<RigView>(job.rig, job.scene, job.width, job.height, job.render);
      camera_ = job.camera.value_or(Camera::rig_default());
    } else {
      const models::ArmModel arm = models::load_arm_urdf(job.arm_urdf);
      for (size_t i = 0; i < joints.size() && i < arm.joints.size(); ++i)
        if (joints.size() != arm.joints.size() || joints[i] != arm.joints[i].name)
          throw std::runtime_error(job.truth_csv + ":1: joint columns do not match " +
                                   job.arm_urdf + " (column q_" + joints[i] + ")");
      view_.emplace<ArmView>(arm, job.scene, job.width, job.height, job.render);
      camera_ = job.camera.value_or(Camera::arm_default());
    }
  }
  void render(const TruthSample& s, const EstimateQ* e, Image& out) {
    std::visit(
        [&](auto& v) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(v)>, std::monostate>)
            v.render(s, e, camera_, out);
        },
        view_);
  }

 private:
  std::variant<std::monostate, ArmView, RigView> view_;
  Camera camera_;
};

std::vector<EstimateRow> load_estimate(const RenderJob& job) {
  return job.estimate_csv.empty() ? std::vector<EstimateRow>{}
                                  : read_estimate_csv(job.estimate_csv, job.estimate_prefix);
}

}  // namespace

RenderJobResult run_render_job(const RenderJob& job) {
  if (job.every_n < 1) throw std::invalid_argument("render: every_n must be >= 1");
  if (!job.png_frames && !job.mp4) throw std::invalid_argument("render: neither frames nor mp4");
  if (job.out_dir.empty()) throw std::invalid_argument("render: no output directory");
  const std::vector<EstimateRow> est = load_estimate(job);
  TruthCsvReader reader(job.truth_csv);
  AnyView view(job, reader.joint_names());
  RenderJobResult res;
  const std::filesystem::path out(job.out_dir);
  io::prepare_output_dir(out.string());
  std::optional<FrameSequence> seq;
  if (job.png_frames) {
    res.frames_dir = (out / "frames").string();
    io::prepare_output_dir(res.frames_dir);
    seq.emplace(res.frames_dir, job.every_n);
  }
  // The first two rows give the sample period, hence the video's frame rate.
  TruthSample rows[2];
  int have = 0;
  while (have < 2 && reader.next(rows[have])) ++have;
  if (have == 0) throw std::runtime_error(job.truth_csv + ": no samples");
  const int64_t dt_ns = have == 2 ? rows[1].t_ns - rows[0].t_ns : 1000000;
  if (dt_ns <= 0) throw std::runtime_error(job.truth_csv + ":3: time does not advance");
  std::optional<VideoWriter> video;
  if (job.mp4) {
    const int64_t den = dt_ns * job.every_n;
    const int64_t g = std::gcd<int64_t>(1000000000, den);
    res.video_fps = 1e9 / static_cast<double>(den);
    res.mp4_path = (out / "render.mp4").string();
    video.emplace(res.mp4_path, job.width, job.height, static_cast<int>(1000000000 / g),
                  static_cast<int>(den / g));
  }
  Image img;
  const auto process = [&](const TruthSample& s) {
    const int64_t i = res.truth_rows++;
    if (i % job.every_n != 0) return;
    const EstimateRow* e = estimate_at(est, s.t_ns);
    const auto t0 = std::chrono::steady_clock::now();
    view.render(s, e ? &e->q_WS : nullptr, img);
    res.render_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (seq) seq->write(img);
    if (video) video->write(img);
    ++res.frames;
  };
  for (int k = 0; k < have; ++k) process(rows[k]);
  TruthSample s;
  while (reader.next(s)) process(s);
  if (video) video->close();
  return res;
}

void render_still(const RenderJob& job, double t_s, const std::string& png_path) {
  const std::vector<EstimateRow> est = load_estimate(job);
  TruthCsvReader reader(job.truth_csv);
  const int64_t t_ns = std::llround(t_s * 1e9);
  TruthSample s, best;
  bool any = false;
  while (reader.next(s)) {
    if (!any || std::llabs(s.t_ns - t_ns) < std::llabs(best.t_ns - t_ns)) best = s;
    any = true;
    if (s.t_ns >= t_ns) break;
  }
  if (!any) throw std::runtime_error(job.truth_csv + ": no samples");
  AnyView view(job, reader.joint_names());
  Image img;
  const EstimateRow* e = estimate_at(est, best.t_ns);
  view.render(best, e ? &e->q_WS : nullptr, img);
  write_png(png_path, img);
}

namespace {
int run_cli(const RenderJob& job) {
  try {
    const RenderJobResult r = run_render_job(job);
    std::cout << "render: " << r.frames << " frames from " << r.truth_rows << " samples";
    if (!r.frames_dir.empty()) std::cout << ", PNGs in " << r.frames_dir;
    if (!r.mp4_path.empty())
      std::cout << ", video " << r.mp4_path << " at " << r.video_fps << " fps";
    if (r.render_seconds > 0)
      std::cout << " (" << r.frames / r.render_seconds << " frames/s drawn)";
    std::cout << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "armtwin render: " << e.what() << "\n";
    return 1;
  }
}
RenderJob cli_job(const std::string& truth_csv, const std::string& estimate_csv,
                  const std::string& out_dir, int every_n, bool mp4) {
  RenderJob job;
  job.truth_csv = truth_csv;
  job.estimate_csv = estimate_csv;
  job.out_dir = out_dir;
  job.every_n = every_n;
  job.mp4 = mp4;
  return job;
}
}  // namespace

int render_truth_csv(const std::string& truth_csv, const std::string& estimate_csv,
                     const std::string& out_dir, int every_n, bool mp4, const Camera& camera) {
  RenderJob job = cli_job(truth_csv, estimate_csv, out_dir, every_n, mp4);
  job.camera = camera;
  return run_cli(job);
}

int render_truth_csv(const std::string& truth_csv, const std::string& estimate_csv,
                     const std::string& out_dir, int every_n, bool mp4) {
  return run_cli(cli_job(truth_csv, estimate_csv, out_dir, every_n, mp4));
}

}  // namespace armtwin::sim::render
