#include "sim/render/video_writer.hpp"

#include "sim/io/text_io.hpp"
#include "sim/render/osmesa_context.hpp"

#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

namespace armtwin::sim::render {
using io::shell_quote;
namespace {

// Writes to a pipe whose reader died must fail with EPIPE instead of killing the process: block
// SIGPIPE on this thread around the write and swallow a pending one afterwards.
class SigpipeGuard {
 public:
  SigpipeGuard() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~SigpipeGuard() {
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE)) {
      const timespec zero{0, 0};
      sigtimedwait(&set_, nullptr, &zero);
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }

 private:
  sigset_t set_, old_;
};

}  // namespace

std::string video_encoder() {
  static const std::string encoder = [] {
    std::FILE* p = popen("ffmpeg -hide_banner -encoders 2>/dev/null", "r");
    if (!p) throw RenderError("cannot run ffmpeg (install Debian's ffmpeg)");
    std::string out;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int status = pclose(p);
    if (status != 0 || out.find("mpeg4") == std::string::npos)
      throw RenderError("ffmpeg is missing or lists no usable encoder (install Debian's ffmpeg)");
    return std::string(out.find(" libx264 ") != std::string::npos ? "libx264" : "mpeg4");
  }();
  return encoder;
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, int fps_num, int fps_den)
    : path_(path), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw RenderError(path + ": video size " + std::to_string(width) + "x" +
                      std::to_string(height) + " must be positive and even (yuv420p)");
  if (fps_num <= 0 || fps_den <= 0) throw RenderError(path + ": frame rate must be positive");
  encoder_ = video_encoder();
  std::string cmd = "ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                    std::to_string(width) + "x" + std::to_string(height) + " -r " +
                    std::to_string(fps_num) + "/" + std::to_string(fps_den) + " -i - -c:v " +
                    encoder_ + " -pix_fmt yuv420p";
  cmd += encoder_ == "libx264" ? " -preset veryfast -crf 20" : " -q:v 3";
  try {
    file_ = std::make_unique<io::AtomicFile>(path);
  } catch (const std::runtime_error& e) {  // also std::filesystem::filesystem_error
    throw RenderError(path + ": " + e.what());
  }
  cmd += " -f mp4 " + shell_quote(file_->tmp_path());
  pipe_ = popen(cmd.c_str(), "w");
  if (!pipe_) throw RenderError(path + ": cannot start ffmpeg: " + std::strerror(errno));
}

VideoWriter::~VideoWriter() {
  if (pipe_) {
    SigpipeGuard guard;
    pclose(pipe_);
  }
  file_.reset();  // without close(): removes the temporary file
}

void VideoWriter::write(const Image& f) {
  if (!pipe_) throw RenderError(path_ + ": write after close");
  if (f.width != width_ || f.height != height_ || f.rgb.size() != size_t(width_) * height_ * 3)
    throw RenderError(path_ + ": frame " + std::to_string(frames_) + " is " +
                      std::to_string(f.width) + "x" + std::to_string(f.height) + ", video " +
                      std::to_string(width_) + "x" + std::to_string(height_));
  SigpipeGuard guard;
  if (std::fwrite(f.rgb.data(), 1, f.rgb.size(), pipe_) != f.rgb.size())
    throw RenderError(path_ + ": ffmpeg stopped reading at frame " + std::to_string(frames_));
  ++frames_;
}

void VideoWriter::close() {
  if (!pipe_) return;
  int status;
  {
    SigpipeGuard guard;
    status = pclose(pipe_);
  }
  pipe_ = nullptr;
  const std::unique_ptr<io::AtomicFile> file = std::move(file_);
  if (status != 0 || frames_ == 0) {
    throw RenderError(path_ + ": ffmpeg failed (exit status " +
                      std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ", " +
                      std::to_string(frames_) + " frames)");
  }
  try {
    file->commit();
  } catch (const std::runtime_error& e) {
    throw RenderError(e.what());
  }
}

std::string frame_path(const std::string& dir, int64_t index, const std::string& prefix) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%06lld.png", static_cast<long long>(index));
  return (std::filesystem::path(dir) / (prefix + buf)).string();
}

FrameSequence::FrameSequence(std::string dir, int every_n, std::string prefix)
    : dir_(std::move(dir)), prefix_(std::move(prefix)), every_n_(every_n) {
  if (every_n_ < 1) throw std::invalid_argument("FrameSequence: every_n must be >= 1");
}

std::string FrameSequence::write(const Image& frame) {
  const std::string p = frame_path(dir_, next_, prefix_);
  write_png(p, frame);
  ++next_;
  return p;
}

}  // namespace armtwin::sim::render
