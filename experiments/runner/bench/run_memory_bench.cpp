// Memory of `armtwin run` against the run's length: the shipped arm_tracking scenario with its
// motion lengthened to each duration given (default 60 s and 1,800 s), each run as a child
// process whose peak resident set (wait4's ru_maxrss) is printed beside the first's. A run whose
// memory grows with its length shows here; the goal is within 5 % from 60 s to 1,800 s.
//
//   build/experiments/run_memory_bench [--armtwin PATH] [DURATION_S ...]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The scenario text with its [motion] duration set to `duration_s`.
std::string with_motion_duration(const std::string& text, double duration_s) {
  std::istringstream in(text);
  std::string out, line, table;
  bool replaced = false;
  while (std::getline(in, line)) {
    const size_t b = line.find_first_not_of(" \t");
    const std::string body = b == std::string::npos ? "" : line.substr(b);
    if (body.starts_with("[")) table = body.substr(0, body.find(']') + 1);
    if (table == "[motion]" && body.starts_with("duration") &&
        body.find_first_not_of(" \t", 8) != std::string::npos &&
        body[body.find_first_not_of(" \t", 8)] == '=') {
      char buf[64];
      std::snprintf(buf, sizeof buf, "duration = \"%.17g s\"", duration_s);
      line = buf;
      replaced = true;
    }
    out += line + "\n";
  }
  if (!replaced) throw std::runtime_error("the scenario has no [motion] duration to set");
  return out;
}

struct ChildRun {
  long max_rss_kib = 0;
  double wall_s = 0.0;
};

// Runs `armtwin run scenario -o out` as a child, its output kept out of the figures' way.
ChildRun run_child(const std::string& armtwin, const std::string& scenario, const std::string& out,
                   const std::string& log) {
  std::fflush(nullptr);  // the child must not print the parent's buffered lines again
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (!std::freopen(log.c_str(), "w", stdout) || !std::freopen(log.c_str(), "a", stderr))
      std::_Exit(127);
    ::execl(armtwin.c_str(), armtwin.c_str(), "run", scenario.c_str(), "-o", out.c_str(),
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  int status = 0;
  rusage ru{};
  if (::wait4(pid, &status, 0, &ru) != pid) throw std::runtime_error("wait4 failed");
  ChildRun r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.max_rss_kib = ru.ru_maxrss;  // kibibytes on Linux
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(armtwin + " run " + scenario + " failed (see " + log + ")");
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string armtwin = std::string(ARMTWIN_BINARY_DIR) + "/armtwin";
  std::vector<double> durations;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--armtwin" && i + 1 < argc) {
      armtwin = argv[++i];
    } else if (a == "-h" || a == "--help") {
      std::printf("usage: %s [--armtwin PATH] [DURATION_S ...]  (default 60 1800)\n", argv[0]);
      return 0;
    } else {
      char* end = nullptr;
      const double d = std::strtod(a.c_str(), &end);
      if (end == a.c_str() || *end || !(d > 0.0) || d > 1e6) {
        std::fprintf(stderr, "%s: not a duration in seconds: %s\n", argv[0], a.c_str());
        return 2;
      }
      durations.push_back(d);
    }
  }
  if (durations.empty()) durations = {60.0, 1800.0};

  const fs::path dir =
      fs::temp_directory_path() / ("armtwin_run_memory_bench_" + std::to_string(::getpid()));
  try {
    const std::string source =
        read_file(std::string(ARMTWIN_SOURCE_DIR) + "/experiments/scenarios/arm_tracking.toml");
    fs::create_directories(dir);
    std::printf("armtwin run arm_tracking.toml, [motion] duration set; peak RSS of the child\n");
    std::printf("%12s %12s %10s %9s %10s\n", "duration_s", "max_rss_KiB", "MiB", "wall_s",
                "vs_first");
    long first_kib = 0;
    double worst = 0.0;  // largest |ratio - 1| after the first
    for (size_t k = 0; k < durations.size(); ++k) {
      const std::string tag = std::to_string(k);
      const std::string scenario = (dir / ("arm_tracking_" + tag + ".toml")).string();
      std::ofstream(scenario) << with_motion_duration(source, durations[k]);
      const ChildRun r = run_child(armtwin, scenario, (dir / ("out_" + tag)).string(),
                                   (dir / ("run_" + tag + ".log")).string());
      if (k == 0) first_kib = r.max_rss_kib;
      const double ratio = static_cast<double>(r.max_rss_kib) / static_cast<double>(first_kib);
      if (k > 0) worst = std::max(worst, std::abs(ratio - 1.0));
      std::printf("%12.0f %12ld %10.1f %9.2f %10.3f\n", durations[k], r.max_rss_kib,
                  static_cast<double>(r.max_rss_kib) / 1024.0, r.wall_s, ratio);
      std::fflush(stdout);
      fs::remove_all(dir / ("out_" + tag));
    }
    if (durations.size() > 1)
      std::printf("largest difference from the first: %.1f %% (goal: within 5 %%)\n",
                  worst * 100.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_memory_bench: %s\n", e.what());
    std::fprintf(stderr, "(files kept in %s)\n", dir.c_str());
    return 1;
  }
  fs::remove_all(dir);
  return 0;
}
