#include "experiments/runner/progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace armtwin::experiments {

ProgressMode progress_mode(bool quiet) {
  if (quiet) return ProgressMode::kOff;
  return isatty(STDERR_FILENO) ? ProgressMode::kBar : ProgressMode::kLines;
}

Progress::Progress(ProgressMode mode, std::string job, std::FILE* out, double redraw_every_s)
    : mode_(mode), job_(std::move(job)), out_(out), redraw_every_s_(redraw_every_s) {}

Progress::~Progress() { end_stage(); }

void Progress::stage(const std::string& name, size_t total, const std::string& unit) {
  end_stage();
  std::lock_guard<std::mutex> l(mu_);
  if (mode_ == ProgressMode::kOff) return;
  open_ = true;
  name_ = name;
  unit_ = unit;
  what_.clear();
  total_ = total;
  done_ = 0;
  started_ = std::chrono::steady_clock::now();
  if (mode_ == ProgressMode::kLines) {
    std::string line = job_ + ": " + name_;
    if (total_ > 0) line += " (" + std::to_string(total_) + (unit_.empty() ? "" : " " + unit_) + ")";
    std::fprintf(out_, "%s\n", line.c_str());
    std::fflush(out_);
    return;
  }
  draw_locked(true);
}

void Progress::step(const std::string& what) {
  std::lock_guard<std::mutex> l(mu_);
  if (!open_) return;
  ++done_;
  if (!what.empty()) what_ = what;
  if (mode_ == ProgressMode::kBar) draw_locked(false);
}

void Progress::set(size_t done, const std::string& what) {
  std::lock_guard<std::mutex> l(mu_);
  if (!open_) return;
  done_ = done;
  if (!what.empty()) what_ = what;
  if (mode_ == ProgressMode::kBar) draw_locked(false);
}

void Progress::end_stage() {
  std::lock_guard<std::mutex> l(mu_);
  if (!open_) return;
  if (mode_ == ProgressMode::kBar) {
    if (total_ > 0) done_ = std::max(done_, total_);
    draw_locked(true);
    std::fputc('\n', out_);
    std::fflush(out_);
  }
  open_ = false;
}

void Progress::print(std::FILE* to, const std::string& line) {
  std::lock_guard<std::mutex> l(mu_);
  const bool bar = open_ && mode_ == ProgressMode::kBar;
  if (bar) clear_locked();
  std::fprintf(to, "%s\n", line.c_str());
  std::fflush(to);
  if (bar) draw_locked(true);
}

void Progress::clear_locked() {
  std::fputs("\r\033[K", out_);
  std::fflush(out_);
}

void Progress::draw_locked(bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - drawn_).count() < redraw_every_s_ &&
      done_ != total_)
    return;
  drawn_ = now;
  constexpr int kWidth = 30;
  std::string line = "\r\033[K" + job_ + " " + name_;
  if (total_ > 0) {
    const int filled =
        static_cast<int>(kWidth * std::min<size_t>(done_, total_) / total_);
    line += " [" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] " +
            std::to_string(done_) + "/" + std::to_string(total_);
  } else {
    line += " " + std::to_string(done_);
  }
  if (!unit_.empty()) line += " " + unit_;
  char t[32];
  std::snprintf(t, sizeof t, "  %.1f s",
                std::chrono::duration<double>(now - started_).count());
  line += t;
  if (!what_.empty()) line += "  " + what_.substr(0, 40);
  std::fputs(line.c_str(), out_);
  std::fflush(out_);
}

}  // namespace armtwin::experiments
