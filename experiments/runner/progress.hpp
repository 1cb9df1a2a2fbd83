// Progress of a long job on stderr (docs/cli.md "Progress"): on a terminal one updating line per
// stage with a bar, otherwise (a log file, CI) one line per stage; nothing with -q. Every job of
// the CLI that takes more than a few seconds reports through this one class.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace armtwin::experiments {

enum class ProgressMode {
  kOff,    // nothing
  kLines,  // one line when a stage starts
  kBar,    // a bar redrawn in place ("\r"), the line ended with the stage
};

// kOff when `quiet`, kBar when stderr is a terminal, else kLines.
ProgressMode progress_mode(bool quiet);

// A job's stages of counted steps. Thread-safe: workers may call step() while the job's thread
// prints through print(). `redraw_every_s` throttles the bar (0: every step, as tests use).
class Progress {
 public:
  explicit Progress(ProgressMode mode, std::string job, std::FILE* out = stderr,
                    double redraw_every_s = 0.1);
  ~Progress();  // ends an open stage
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Starts a stage (ending the one before) of `total` steps (0: unknown) named in `unit`s:
  // kLines prints "<job>: <name> (<total> <unit>)", kBar draws "<job> <name> [....] 0/<total>".
  void stage(const std::string& name, size_t total = 0, const std::string& unit = "");
  // One more step done, or `done` steps; `what` names the last (a file, a run).
  void step(const std::string& what = "");
  void set(size_t done, const std::string& what = "");
  // Ends the stage: kBar draws it complete and ends its line.
  void end_stage();
  // A line of other output to `to` while a bar is drawn: the bar's line is cleared first and
  // drawn again after, so the two never share a line. Without a bar: just the line.
  void print(std::FILE* to, const std::string& line);

  ProgressMode mode() const { return mode_; }

 private:
  void draw_locked(bool force);
  void clear_locked();

  ProgressMode mode_;
  std::string job_;
  std::FILE* out_;
  double redraw_every_s_;
  std::mutex mu_;
  bool open_ = false;
  std::string name_, unit_, what_;
  size_t total_ = 0, done_ = 0;
  std::chrono::steady_clock::time_point started_, drawn_;
};

}  // namespace armtwin::experiments
