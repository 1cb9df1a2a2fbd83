#include "experiments/tuning/tune_job.hpp"

#include "experiments/report/python.hpp"
#include "experiments/runner/parallel.hpp"
#include "experiments/runner/progress.hpp"
#include "experiments/tuning/evaluation.hpp"
#include "experiments/tuning/tune_outputs.hpp"
#include "sim/io/data_dir.hpp"
#include "sim/io/text_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace armtwin::experiments::tuning {
namespace {

// A set's streams with what evaluating them needs.
struct StreamSet {
  std::vector<SensorStream> streams;
  MahonyCaches caches;
  std::vector<LogStream> logs;
};

// The train and held-out sets, in the order of their work: the streams (recording what is
// missing), then the Mahony caches, then the logs.
void load_sets(const TuneDefinition& def, const std::string& stream_dir, const TuneOptions& opt,
               StreamSet& train, StreamSet& held, Progress& progress) {
  if (!def.train.empty() || !def.held_out.empty())
    progress.stage("streams", def.train.size() + def.held_out.size(), "streams");
  train.streams = load_or_record_streams(def.train, stream_dir, opt.jobs, opt.quiet, &progress);
  held.streams = load_or_record_streams(def.held_out, stream_dir, opt.jobs, opt.quiet, &progress);
  train.caches = mahony_caches(def, train.streams, opt.cache_mahony, opt.jobs);
  held.caches = mahony_caches(def, held.streams, opt.cache_mahony, opt.jobs);
  if (!def.train_logs.empty() || !def.held_out_logs.empty())
    progress.stage("logs", def.train_logs.size() + def.held_out_logs.size(), "logs");
  train.logs = load_log_streams(def.train_logs, opt.jobs);
  held.logs = load_log_streams(def.held_out_logs, opt.jobs);
  progress.end_stage();
}

// The journal of `out` with the shard journals of `merge_dirs` merged in, saved.
Journal load_journal(const TuneDefinition& def, const std::string& out,
                     const std::vector<std::string>& merge_dirs) {
  const std::string definition = journal_fingerprint(def);
  Journal journal(out + "/journal.tsv", definition);
  journal.load();
  for (const auto& dir : merge_dirs) {
    Journal other(dir + "/journal.tsv", definition);
    if (!std::filesystem::exists(dir + "/journal.tsv"))
      throw std::runtime_error(dir + "/journal.tsv: no such journal to merge");
    other.load();
    journal.merge(other);
  }
  journal.save();
  return journal;
}

void plot_sensitivity(const std::string& out, bool quiet) {
  std::string py;
  try {
    py = report::plotting_python("python3");
  } catch (const report::PythonError& e) {
    if (!quiet) std::fprintf(stderr, "warning: no sensitivity.png: %s\n", e.what());
    return;
  }
  using sim::io::shell_quote;
  const std::string script = sim::io::data_path("experiments/tuning/plot_sensitivity.py");
  const std::string cmd = shell_quote(py) + " " + shell_quote(script) + " " +
                          shell_quote(out + "/sensitivity.csv") + " " +
                          shell_quote(out + "/sensitivity.png") + " >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0 && !quiet)
    std::fprintf(stderr, "warning: no sensitivity.png (python3-matplotlib missing?)\n");
}

// The rows of scores.csv of one set: each stream and log with its own parameters and the best.
void add_entries(const TuneDefinition& def, const char* set, const StreamSet& ss,
                 const std::vector<double>& best_u, int jobs, std::vector<EntryScore>& entries) {
  for (size_t i = 0; i < ss.streams.size(); ++i) {
    // One stream at a time, with its own cache (made for the stream in `ss`, not for a copy).
    const SensorStream& s = ss.streams[i];
    const MahonyCache* cache = ss.caches[i].get();
    entries.push_back({set, s.scenario, std::to_string(s.seed),
                       stream_objective(def, s, cache, nullptr),
                       stream_objective(def, s, cache, &best_u)});
  }
  std::vector<EntryScore> log_rows(ss.logs.size());
  parallel_for(ss.logs.size() * 2, jobs, [&](size_t k) {
    const LogStream& l = ss.logs[k / 2];
    const double v =
        combine(log_metrics(l.log, log_params_at(def, k % 2 ? &best_u : nullptr), def.objective),
                def.objective);
    (k % 2 ? log_rows[k / 2].objective_best : log_rows[k / 2].objective_default) = v;
  });
  for (size_t i = 0; i < ss.logs.size(); ++i) {
    log_rows[i].set = set;
    log_rows[i].name = ss.logs[i].name;
    entries.push_back(log_rows[i]);
  }
}

}  // namespace

TuneResult run_tune(const TuneDefinition& def, const TuneOptions& opt) {
  const std::string out = opt.out_dir.empty() ? "out/tune/" + def.name : opt.out_dir;
  const std::string stream_dir = opt.stream_dir.empty() ? out + "/streams" : opt.stream_dir;
  sim::io::prepare_output_dir(out);
  Progress progress(progress_mode(opt.quiet), "tune");
  StreamSet train, held;
  load_sets(def, stream_dir, opt, train, held, progress);
  Journal journal = load_journal(def, out, opt.merge_dirs);

  const BatchObjective f = [&](const std::vector<std::vector<double>>& pts) {
    std::vector<const std::vector<double>*> ptrs;
    for (const auto& p : pts) ptrs.push_back(&p);
    return evaluate_points(def, train.streams, train.caches, train.logs, ptrs, opt.jobs);
  };
  const auto write_trace = [&](const SearchResult& r) {
    sim::io::write_file_atomically(out + "/trace.csv", trace_csv(def, r.trace));
    progress.set(r.trace.size(), "best " + format_number(r.best.objective));
  };
  // At most the grid (this shard of it) and max_evals Nelder-Mead points.
  const size_t grid_size =
      def.search.grid > 1
          ? grid_points(static_cast<int>(def.params.size()), def.search.grid).size() /
                static_cast<size_t>(std::max(1, def.search.shard_count))
          : 0;
  progress.stage("search", grid_size + static_cast<size_t>(std::max(0, def.search.max_evals)),
                 "points at most");
  TuneResult rep;
  rep.result = search(static_cast<int>(def.params.size()), f, def.search, &journal, write_trace);
  write_trace(rep.result);
  progress.end_stage();
  if (!rep.result.complete) {
    if (!opt.quiet)
      std::printf("shard %d/%d: %zu grid points in %s/journal.tsv (%d evaluated now)\n",
                  def.search.shard_index, def.search.shard_count, rep.result.trace.size(),
                  out.c_str(), rep.result.evaluated);
    return rep;
  }
  const auto& best = rep.result.best;
  for (size_t i = 0; i < def.params.size(); ++i)
    rep.best_values.push_back(to_value(def.params[i], best.u[i]));
  rep.bound_warnings = bound_warnings(def, best.u);

  // Sensitivity: one parameter at a time through the optimum, the others held; journaled too.
  const std::vector<SensitivityProbe> probes = sensitivity_probes(def, best.u);
  std::vector<std::vector<double>> todo;
  for (const auto& p : probes)
    if (!journal.find(p.u)) todo.push_back(p.u);
  if (!todo.empty()) {
    progress.stage("sensitivity", todo.size(), "points");
    for (auto& e : f(todo)) journal.add(e);
    journal.save();
    progress.end_stage();
  }
  sim::io::write_file_atomically(out + "/sensitivity.csv",
                                 sensitivity_csv(def, probes, journal, best.u));
  if (opt.plot) plot_sensitivity(out, opt.quiet);

  // Train and held-out scores, with the streams' own parameters and with the best.
  progress.stage("scores");
  auto score = [&](const StreamSet& ss, const std::vector<double>* u) {
    if (ss.streams.empty() && ss.logs.empty()) return std::nan("");
    return evaluate_points(def, ss.streams, ss.caches, ss.logs, {u}, opt.jobs)[0].objective;
  };
  rep.train_default = score(train, nullptr);
  rep.train_best = best.objective;
  rep.held_out_default = score(held, nullptr);
  rep.held_out_best = score(held, &best.u);

  // The untuned axes of ekf_q and ekf_r0: the first training scenario's, or with logs alone the
  // defaults (so `armtwin log --fusion best.toml` runs the parameters scored here).
  fusion::FilterSettings<float> best_settings = log_params_at(def, &best.u);
  if (!train.streams.empty())
    best_settings.mahony_ekf = params_at(train.streams[0], def, &best.u)[0];
  rep.best_file = out + "/best.toml";
  sim::io::write_file_atomically(rep.best_file, best_toml(def, rep, best_settings));

  add_entries(def, "train", train, best.u, opt.jobs, rep.entries);
  add_entries(def, "held_out", held, best.u, opt.jobs, rep.entries);
  sim::io::write_file_atomically(out + "/scores.csv", scores_csv(rep.entries));
  progress.end_stage();
  if (!opt.quiet) print_summary(def, rep, !held.streams.empty() || !held.logs.empty(), out);
  return rep;
}

}  // namespace armtwin::experiments::tuning
