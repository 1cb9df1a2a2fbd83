#include "experiments/suite/suite_internal.hpp"

#include "sim/io/text_io.hpp"

#include "experiments/runner/parallel.hpp"
#include "experiments/suite/text.hpp"
#include "firmware/tools/fusion_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <string_view>
#include <thread>

namespace armtwin::experiments::suite::detail {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// One run of the suite: its record (filled by the run), its scenario file and its truth.
struct Job {
  SuiteRun rec;
  std::string scenario_path;
  bool runs_mahony_ekf = false;         // its scenario's nodes run the Mahony-EKF
  std::string truth_key;                // runs with the same key replay one truth
  size_t group = 0;                     // index of its truth_key's group
  std::optional<EkfSweepStream> sweep;  // a run of [suite.ekf_sweep]'s experiment as defined
};

// What every run of a suite reads beside its scenario.
struct RunContext {
  const SuiteDefinition* def = nullptr;
  const SuiteOptions* opt = nullptr;
  std::string revision;
  bool sweep_on = false;        // [suite.ekf_sweep]'s experiment is among the chosen
  EkfSweepParams sweep_params;  // its grid, one thread (each run sweeps on its worker)
};

// Circular means of the true Euler angles over the scoring window, from the run's series.csv.
std::array<std::array<double, 3>, 2> truth_means(const std::string& csv, const Window& w) {
  std::ifstream in(csv);
  if (!in) throw SuiteError("cannot read " + csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> cols = sim::io::split_csv(line);
  std::array<std::array<int, 3>, 2> idx{};
  int last = 0;  // the last column read
  const char* nodes[2] = {"ua", "fa"};
  for (int n = 0; n < 2; ++n)
    for (int a = 0; a < 3; ++a) {
      const std::string want = std::string(nodes[n]) + "_true_" + kAngleKeys[a] + "_deg";
      idx[n][a] = -1;
      for (size_t i = 0; i < cols.size(); ++i)
        if (cols[i] == want) idx[n][a] = static_cast<int>(i);
      if (idx[n][a] < 0) throw SuiteError(csv + ": no column " + want);
      last = std::max(last, idx[n][a]);
    }
  std::array<std::array<double, 3>, 2> s{}, c{};
  std::vector<std::string_view> cells;
  for (size_t line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty()) continue;
    sim::io::split_csv(line, cells);
    if (!w.contains(csv_number(cells[0]))) continue;
    if (cells.size() <= static_cast<size_t>(last))
      throw SuiteError(csv + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                       " columns, the header has " + std::to_string(cols.size()));
    for (int n = 0; n < 2; ++n)
      for (int a = 0; a < 3; ++a) {
        const double v = csv_number(cells[static_cast<size_t>(idx[n][a])]) * kDeg;
        s[n][a] += std::sin(v);
        c[n][a] += std::cos(v);
      }
  }
  std::array<std::array<double, 3>, 2> m{};
  for (int n = 0; n < 2; ++n)
    for (int a = 0; a < 3; ++a) m[n][a] = std::atan2(s[n][a], c[n][a]);
  return m;
}

void progress_line(size_t done, size_t total, double elapsed_s, const std::string& what) {
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::fprintf(stderr, "\rsuite [%.*s%*s] %zu/%zu runs %5.1f s  %-28.28s", filled,
               "##############################", width - filled, "", done, total, elapsed_s,
               what.c_str());
  std::fflush(stderr);
}

// Every run's scenario file, written and validated: the runs as defined (algorithm ""), then one
// set per side-by-side algorithm under algorithms/<name>/. A "mahony_ekf" run whose run as
// defined already runs the Mahony-EKF would repeat it: that run's index goes into `reused`.
std::vector<Job> plan_jobs(const RunPlan& plan, const SuiteOptions& opt,
                           std::vector<size_t>& reused) {
  const SuiteDefinition& def = *plan.def;
  const std::vector<size_t>& chosen = plan.chosen;
  const int seeds = plan.seeds;
  std::vector<Job> jobs;
  std::vector<std::string> sets = {""};
  sets.insert(sets.end(), plan.algorithms.begin(), plan.algorithms.end());
  for (const std::string& algorithm : sets) {
    // Every set visits the runs in the order of the defined set, whose jobs come first: the
    // defined run of this one is jobs[defined].
    size_t defined = 0;
    for (size_t ei : chosen) {
      const Experiment& e = def.experiments[ei];
      if (!algorithm.empty() && !e.compare) {
        defined += e.points.size() * static_cast<size_t>(seeds);
        continue;
      }
      for (size_t pi = 0; pi < e.points.size(); ++pi)
        for (int s = 0; s < seeds; ++s, ++defined) {
          // The chosen scenario is the defined one with fusion.algorithm = "mahony_ekf", so
          // where the defined run already runs the Mahony-EKF the two are the same run.
          if (algorithm == "mahony_ekf" && jobs[defined].runs_mahony_ekf) {
            reused.push_back(defined);
            continue;
          }
          Job j;
          j.rec.experiment = ei;
          j.rec.point = pi;
          j.rec.algorithm = algorithm;
          j.rec.seed_index = s;
          j.rec.dir = (algorithm.empty() ? "runs/" : "algorithms/" + algorithm + "/") + e.id;
          if (e.points.size() > 1) j.rec.dir.append("/").append(slug(e.points[pi].label));
          j.rec.dir.append("/seed_").append(std::to_string(s));
          const std::string dir = opt.out_dir + "/" + j.rec.dir;
          sim::io::prepare_output_dir(dir);
          j.scenario_path = dir + "/scenario.toml";
          sim::io::write_file_atomically(
              j.scenario_path, generate_scenario_text(def, ei, pi, s, opt.short_run, algorithm));
          // Validate now: errors name the generated file and the key.
          const Scenario sc = load_scenario(j.scenario_path);
          j.runs_mahony_ekf = load_run_config(sc).system.node[0].firmware.algorithm ==
                              fusion::Algorithm::kMahonyEkf;
          j.rec.seed = sc.seed;
          j.truth_key = opt.share_truth ? truth_key(sc) : j.rec.dir;
          jobs.push_back(std::move(j));
        }
    }
  }
  return jobs;
}

// Runs one job (without the scheduler's lock); "" or why it failed.
std::string run_job(Job& j, const RunContext& ctx, const RecordedTruth* truth) {
  const SuiteDefinition& def = *ctx.def;
  const SuiteOptions& opt = *ctx.opt;
  std::string error;
  try {
    const Scenario sc = load_scenario(j.scenario_path);
    RunConfig rc = load_run_config(sc);
    if (auto set = def.fusion_sets.find(j.rec.algorithm); set != def.fusion_sets.end())
      for (auto& node : rc.system.node)
        firmware::tools::read_fusion_file(set->second, node.firmware.fusion);
    if (!opt.fusion_file.empty())
      for (auto& node : rc.system.node)
        firmware::tools::read_fusion_file(opt.fusion_file, node.firmware.fusion);
    RunOutputs out;
    out.dir = opt.out_dir + "/" + j.rec.dir;
    out.series_every = 10;
    out.progress = false;
    out.revision = ctx.revision;
    const bool sweep = ctx.sweep_on && j.rec.algorithm.empty() &&
                       def.experiments[j.rec.experiment].id == def.ekf_sweep->experiment;
    std::optional<StreamRecorder> recorder;
    if (sweep) {
      recorder.emplace(sc, rc);
      out.on_tick = recorder->on_tick();
    }
    j.rec.result = run_scenario(sc, rc, out, truth);
    // A failed run's statistics are over no estimate: no table may show them as a result.
    if (j.rec.result.faults.failed())
      throw std::runtime_error("the run failed: " + j.rec.result.faults.failures.front() + " (" +
                               out.dir + "/metrics.json)");
    if (sweep) {
      EkfSweepParams p = ctx.sweep_params;
      p.settle_band_rad = rc.settle_band_rad;
      const SensorStream stream = recorder->take();
      j.sweep =
          sweep_stream(stream, def.experiments[j.rec.experiment].points[j.rec.point].label, p);
    }
    j.rec.truth_mean_rad = truth_means(out.dir + "/series.csv", rc.window);
  } catch (const std::exception& ex) {
    error = j.rec.dir + ": " + ex.what();
  }
  return error;
}

// Runs the jobs on n_threads workers, drawing the progress line on stderr when `progress`.
// Runs with the same truth_key form a group: its truth is recorded once, replayed by each of its
// runs and released after the last. A worker takes a run whose truth is recorded before it
// records another, so at most about one truth per worker is held at a time. A group of one
// generates its truth as it runs. Returns the number of truths; throws SuiteError naming the
// first run that failed.
size_t run_jobs(std::vector<Job>& jobs, const RunContext& ctx, int n_threads, bool progress,
                std::chrono::steady_clock::time_point wall0) {
  struct Group {
    std::vector<size_t> jobs;
    std::shared_ptr<const RecordedTruth> truth;
    size_t left = 0;  // runs not finished
  };
  std::vector<Group> groups;
  {
    std::map<std::string, size_t> group_of;
    for (size_t i = 0; i < jobs.size(); ++i) {
      const auto [it, fresh] = group_of.emplace(jobs[i].truth_key, groups.size());
      if (fresh) groups.emplace_back();
      groups[it->second].jobs.push_back(i);
      jobs[i].group = it->second;
      ++groups[it->second].left;
    }
  }
  std::deque<size_t> ready;  // jobs whose truth is recorded
  size_t next_group = 0, recording = 0, truths = 0;
  std::atomic<size_t> done{0};
  std::mutex mu;
  std::condition_variable cv, progress_cv;
  std::string first_error, last_name;
  auto fail = [&](const std::string& what) {  // with mu held
    if (first_error.empty()) first_error = what;
    cv.notify_all();
  };
  auto finish_job = [&](Job& j, const std::string& error) {  // without mu held
    std::lock_guard<std::mutex> l(mu);
    if (!error.empty()) fail(error);
    last_name = j.rec.dir;
    done.fetch_add(1);
    progress_cv.notify_all();
  };
  auto worker = [&] {
    std::unique_lock<std::mutex> l(mu);
    while (first_error.empty()) {
      if (!ready.empty()) {
        const size_t i = ready.front();
        ready.pop_front();
        Group& g = groups[jobs[i].group];
        std::shared_ptr<const RecordedTruth> truth = g.truth;
        l.unlock();
        finish_job(jobs[i], run_job(jobs[i], ctx, truth.get()));
        truth.reset();
        l.lock();
        if (--g.left == 0) g.truth.reset();
        continue;
      }
      if (next_group < groups.size()) {
        Group& g = groups[next_group++];
        ++truths;
        if (g.jobs.size() == 1) {
          l.unlock();
          finish_job(jobs[g.jobs[0]], run_job(jobs[g.jobs[0]], ctx, nullptr));
          l.lock();
          continue;
        }
        ++recording;
        l.unlock();
        std::shared_ptr<const RecordedTruth> truth;
        std::string error;
        try {
          truth = std::make_shared<const RecordedTruth>(
              record_truth(load_scenario(jobs[g.jobs[0]].scenario_path).truth));
        } catch (const std::exception& ex) {
          error = jobs[g.jobs[0]].rec.dir + " (its truth): " + ex.what();
        }
        l.lock();
        --recording;
        if (!error.empty()) {
          fail(error);
          break;
        }
        g.truth = std::move(truth);
        ready.insert(ready.end(), g.jobs.begin(), g.jobs.end());
        cv.notify_all();
        continue;
      }
      if (recording == 0) break;  // nothing left to run or to wait for
      cv.wait(l);
    }
    cv.notify_all();
  };
  BackgroundThreads pool;
  for (int t = 0; t < n_threads; ++t) pool.start(worker);
  if (progress) {
    std::unique_lock<std::mutex> l(mu);
    while (done.load() < jobs.size() && first_error.empty()) {
      progress_cv.wait_for(l, std::chrono::milliseconds(250));
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      progress_line(done.load(), jobs.size(), el, last_name);
    }
  }
  pool.join();
  if (progress) std::fputc('\n', stderr);
  if (!first_error.empty()) throw SuiteError("run failed: " + first_error);
  return truths;
}

}  // namespace

void execute_runs(const RunPlan& plan, const SuiteOptions& opt,
                  std::chrono::steady_clock::time_point started, SuiteResult& res) {
  const SuiteDefinition& def = *plan.def;
  RunContext ctx;
  ctx.def = &def;
  ctx.opt = &opt;
  ctx.revision = plan.revision;
  ctx.sweep_on = def.ekf_sweep && [&] {
    for (size_t ei : plan.chosen)
      if (def.experiments[ei].id == def.ekf_sweep->experiment) return true;
    return false;
  }();
  if (def.ekf_sweep) {
    ctx.sweep_params = def.ekf_sweep->params;
    ctx.sweep_params.jobs = 1;  // each run sweeps its own stream on its worker
  }
  std::vector<size_t> reused;  // indices into jobs of defined runs that serve as "mahony_ekf"
  std::vector<Job> jobs = plan_jobs(plan, opt, reused);

  const bool progress = opt.progress < 0 ? isatty(STDERR_FILENO) != 0 : opt.progress > 0;
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int n_threads = std::max(
      1, std::min<int>(opt.jobs > 0 ? opt.jobs : std::min(2, hw), static_cast<int>(jobs.size())));
  const size_t truths = run_jobs(jobs, ctx, n_threads, progress, started);

  res.runs_executed = jobs.size();
  res.truths_generated = truths;
  for (size_t k : reused) {
    SuiteRun r = jobs[k].rec;
    r.algorithm = "mahony_ekf";
    res.algorithm_runs.push_back(std::move(r));
  }
  if (ctx.sweep_on) {
    std::vector<EkfSweepStream> swept;
    for (auto& j : jobs)
      if (j.sweep) swept.push_back(std::move(*j.sweep));
    const double r0 = swept.empty() ? 0.0 : swept[0].default_r0_rad2;
    const double q = swept.empty() ? 0.0 : swept[0].default_q_rad2_s;
    res.ekf_sweep = collect_ekf_sweep(std::move(swept), ctx.sweep_params, r0, q);
  }
  for (auto& j : jobs)
    (j.rec.algorithm.empty() ? res.runs : res.algorithm_runs).push_back(std::move(j.rec));
}

}  // namespace armtwin::experiments::suite::detail
