#include "experiments/twin/recording.hpp"

#include "experiments/runner/runner.hpp"
#include "sim/io/config_error.hpp"
#include "sim/io/text_io.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace armtwin::experiments::twin {

namespace {
constexpr double kRadToDeg = 57.29577951308232;
constexpr const char* kNodes[2] = {"ua", "fa"};
constexpr const char* kQ[4] = {"qw", "qx", "qy", "qz"};
constexpr const char* kAngles[5] = {"elbow_flexion_deg", "pronation_deg", "carrying_deg",
                                    "elbow_flexion_paper_deg", "pronation_paper_deg"};

std::string header() {
  std::string h = "t_s,rx_s,seq,flags";
  for (const char* m : {"after", "before"})
    for (const char* n : kNodes)
      for (const char* c : kQ) h += std::string(",") + m + "_" + n + "_" + c;
  for (const char* a : kAngles) h += std::string(",") + a;
  return h + "\n";
}

std::string header_column(std::size_t i) {
  const auto cols = sim::io::split_csv(header().substr(0, header().size() - 1));
  return i < cols.size() ? cols[i] : "";
}
}  // namespace

std::vector<std::string> recording_files(const std::string& dir) {
  std::vector<std::string> out;
  for (const char* f : {kRawLogFile, kFramesFile, kMirrorFile, kStatsFile, kScenarioFile})
    if (std::filesystem::exists(std::filesystem::path(dir) / f)) out.emplace_back(f);
  return out;
}

RecordedFrame to_recorded_frame(const TwinSample& s) {
  RecordedFrame r;
  const auto& f = s.frame;
  r.t_s = static_cast<double>(s.t_device_us) * 1e-6;
  r.rx_s = static_cast<double>(s.rx_ns) * 1e-9;
  r.seq = s.seq;
  r.flags = f.flags;
  r.q_after_WS[0] = Eigen::Quaterniond(f.q_WU[0], f.q_WU[1], f.q_WU[2], f.q_WU[3]);
  r.q_after_WS[1] = Eigen::Quaterniond(f.q_WF[0], f.q_WF[1], f.q_WF[2], f.q_WF[3]);
  r.q_before_WS[0] = from_rpy(f.rpy_before_U);
  r.q_before_WS[1] = from_rpy(f.rpy_before_F);
  r.joint = joint_angles(f);
  return r;
}

struct FramesCsvWriter::Impl {
  explicit Impl(const std::string& path) : file(path) {}
  sim::io::AtomicFile file;
};

FramesCsvWriter::FramesCsvWriter(const std::string& path) : impl_(std::make_unique<Impl>(path)) {
  std::fputs(header().c_str(), impl_->file.get());
}
FramesCsvWriter::~FramesCsvWriter() = default;

void FramesCsvWriter::write(const TwinSample& s) {
  const RecordedFrame r = to_recorded_frame(s);
  std::FILE* f = impl_->file.get();
  std::fprintf(f, "%.6f,%.6f,%u,%u", r.t_s, r.rx_s, static_cast<unsigned>(r.seq),
               static_cast<unsigned>(r.flags));
  for (const auto* qs : {&r.q_after_WS, &r.q_before_WS})
    for (const auto& q : *qs) std::fprintf(f, ",%.9g,%.9g,%.9g,%.9g", q.w(), q.x(), q.y(), q.z());
  const FrameJointAngles& j = r.joint;
  for (double a : {j.elbow_flexion_rad, j.pronation_rad, j.carrying_rad, j.elbow_flexion_paper_rad,
                   j.pronation_paper_rad})
    std::fprintf(f, ",%.6f", a * kRadToDeg);
  std::fputc('\n', f);
}

void FramesCsvWriter::commit() {
  impl_->file.commit();
}

std::vector<RecordedFrame> read_frames_csv(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error(path + ": cannot open");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> guard(f, &std::fclose);
  std::string line;
  if (!sim::io::read_line(f, line) || line + "\n" != header())
    throw sim::io::ConfigError(path, 1, 1, "",
                               "not a twin frames.csv (header differs from docs/twin.md)");
  std::vector<RecordedFrame> out;
  std::vector<std::string_view> cells;
  const std::size_t want = 4 + 16 + 5;
  for (int64_t line_no = 2; sim::io::read_line(f, line); ++line_no) {
    sim::io::split_csv(line, cells);
    if (cells.size() != want)
      throw sim::io::ConfigError(
          path, static_cast<int>(line_no), 1, "",
          std::to_string(cells.size()) + " columns, expected " + std::to_string(want));
    double v[4 + 16 + 5];
    for (std::size_t i = 0; i < want; ++i) {
      const auto c = cells[i];
      const auto res = std::from_chars(c.data(), c.data() + c.size(), v[i]);
      if (res.ec != std::errc() || res.ptr != c.data() + c.size())
        throw sim::io::ConfigError(path, static_cast<int>(line_no),
                                   static_cast<int>(c.data() - line.data() + 1), header_column(i),
                                   "not a number: \"" + std::string(c) + "\"");
    }
    RecordedFrame r;
    r.t_s = v[0];
    r.rx_s = v[1];
    r.seq = static_cast<uint16_t>(v[2]);
    r.flags = static_cast<uint8_t>(v[3]);
    for (int n = 0; n < 2; ++n) {
      const double* a = v + 4 + 4 * n;
      const double* b = v + 12 + 4 * n;
      r.q_after_WS[n] = Eigen::Quaterniond(a[0], a[1], a[2], a[3]);
      r.q_before_WS[n] = Eigen::Quaterniond(b[0], b[1], b[2], b[3]);
    }
    constexpr double kDegToRad = 1.0 / kRadToDeg;
    r.joint.elbow_flexion_rad = v[20] * kDegToRad;
    r.joint.pronation_rad = v[21] * kDegToRad;
    r.joint.carrying_rad = v[22] * kDegToRad;
    r.joint.elbow_flexion_paper_rad = v[23] * kDegToRad;
    r.joint.pronation_paper_rad = v[24] * kDegToRad;
    out.push_back(r);
  }
  return out;
}

}  // namespace armtwin::experiments::twin
