#include "experiments/suite/report.hpp"

#include "experiments/report/python.hpp"
#include "experiments/runner/parallel.hpp"
#include "experiments/suite/text.hpp"

#include "sim/io/data_dir.hpp"
#include "sim/io/text_io.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace armtwin::experiments::suite {
namespace fs = std::filesystem;
using sim::io::shell_quote;
namespace {


std::string read_tail(const std::string& path, size_t max_chars) {
  const std::string s = sim::io::read_whole_file(path).value_or("");
  return s.size() > max_chars ? s.substr(s.size() - max_chars) : s;
}

const char* kCss =
    "body{font-family:sans-serif;max-width:1200px;margin:auto;padding:1em;color:#222}"
    "table{border-collapse:collapse;margin:1em 0;font-size:90%}"
    "td,th{border:1px solid #bbb;padding:3px 6px}th{background:#eee}"
    "td.num{text-align:right;font-family:monospace}caption{text-align:left;padding:4px 0}"
    "img{max-width:100%;border:1px solid #ddd;margin:4px 0}"
    ".gap{background:#fff3cd;border:1px solid #e0c060;padding:6px}"
    ".grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(520px,1fr));gap:8px}";

}  // namespace

std::string check_python(const std::string& python) {
  try {
    return report::plotting_python(python);
  } catch (const report::PythonError& e) {
    throw SuiteError(e.what());
  }
}

std::string plots_script_path() {
  if (fs::exists("experiments/report/plots.py")) return "experiments/report/plots.py";
  return sim::io::data_path("experiments/report/plots.py");
}

nlohmann::json write_report(const ReportInputs& in, std::vector<std::string>& notes) {
  const SuiteDefinition& def = *in.def;
  const auto& runs = *in.runs;
  const auto& tabs = *in.tables;
  const std::string& out = in.out_dir;
  sim::io::prepare_output_dir(out + "/tables");
  sim::io::prepare_output_dir(out + "/plots");

  nlohmann::json summary;
  summary["suite"] = fs::path(def.path).filename().string();
  summary["revision"] = in.revision;
  summary["short"] = in.short_run;
  summary["seeds"] = in.seeds;
  summary["experiments"] = nlohmann::json::array();

  // Plot jobs: summary plots from the tables, and the time series of seed 0 of every point.
  nlohmann::json jobs = nlohmann::json::array();
  std::vector<std::vector<std::string>> exp_plots(tabs.size()), exp_series_plots(tabs.size());
  std::string all_md = "# armtwin experiment suite: the paper's tables beside ours\n\n";
  all_md += "Revision " + in.revision + ", " + std::to_string(in.seeds) + " seed(s) per run" +
            (in.short_run ? ", short configuration" : "") + "." +
            (in.seeds > 1 ? " Ours are mean ± std over the seeds; the 95 % confidence interval of "
                            "a mean is ± " +
                                fixed(ci95_half_width(1.0, in.seeds), 2) +
                                " × its std (Student's t)."
                          : std::string()) +
            "\n\n";
  for (size_t k = 0; k < tabs.size(); ++k) {
    const auto& et = tabs[k];
    const Experiment& e = def.experiments[et.experiment];
    all_md += "## " + e.title + "\n\n" + et.description + "\n\n**" + et.headline + "**\n\n";
    for (const auto& t : et.tables) {
      sim::io::write_file_atomically(out + "/tables/" + t.id + ".md", t.markdown());
      sim::io::write_file_atomically(out + "/tables/" + t.id + ".csv", t.csv());
      all_md += t.markdown() + "\n";
    }
    for (const auto& p : et.plots) {
      jobs.push_back(p.json());
      exp_plots[k].push_back(p.png);
    }
    for (const auto& r : runs) {
      if (r.experiment != et.experiment || r.seed_index != 0) continue;
      // Short runs, and experiments that ask for it: the first point's only.
      if ((in.short_run || !e.series_every_point) && r.point != 0) continue;
      std::string stem = "plots/" + e.id;
      if (e.points.size() > 1) stem.append("_").append(slug(e.points[r.point].label));
      const auto& w = r.result.window;
      nlohmann::json j = {
          {"type", "series"},
          {"csv", r.dir + "/series.csv"},
          {"png", stem + "_angles.png"},
          {"errors_png", stem + "_errors.png"},
          {"title", e.title +
                        (e.points.size() > 1 ? ": " + e.points[r.point].label : std::string()) +
                        " (seed " + std::to_string(r.seed) + ")"}};
      if (std::isfinite(w.t_begin_s) || std::isfinite(w.t_end_s))
        j["window"] = {std::isfinite(w.t_begin_s) ? w.t_begin_s : 0.0,
                       std::isfinite(w.t_end_s) ? w.t_end_s : r.result.duration_s};
      jobs.push_back(j);
      exp_series_plots[k].push_back(stem + "_angles.png");
      exp_series_plots[k].push_back(stem + "_errors.png");
    }
  }
  // The EKF's effect: the rig runs replayed over the EKF's R and Q.
  nlohmann::json sweep;
  if (in.ekf_sweep) {
    sweep = write_ekf_sweep(*in.ekf_sweep, out + "/tables");
    all_md += "## The EKF's effect: overshoot and noise over its R and Q\n\n" +
              sweep["statement"].get<std::string>() + "\n\n" +
              sweep["markdown"].get<std::string>() + "\n";
    jobs.push_back({{"type", "ekf_sweep"},
                    {"csv", "tables/ekf_sweep.csv"},
                    {"png", "plots/ekf_sweep.png"},
                    {"title", "EKF sweep on the stepper rig (" +
                                  std::to_string(in.ekf_sweep->streams.size()) + " runs)"}});
  }
  for (const Table* t : {in.algorithms, in.recordings}) {
    if (!t) continue;
    sim::io::write_file_atomically(out + "/tables/" + t->id + ".md", t->markdown());
    sim::io::write_file_atomically(out + "/tables/" + t->id + ".csv", t->csv());
    all_md += "## " + t->title + "\n\n" + t->markdown() + "\n";
  }

  // Notes and gaps: every cell that departs from the paper beyond its seed spread, explained.
  const NotesConfig gap_cfg;
  std::vector<PaperComparison> cells;
  for (const auto& et : tabs)
    for (const auto& t : et.tables)
      cells.insert(cells.end(), t.comparisons.begin(), t.comparisons.end());
  const std::vector<GapNote> gaps = gap_notes(cells, gap_cfg);
  const std::string gap_rule =
      "One line for every cell that differs from the paper by more than max(" +
      fixed(gap_cfg.spread_factor, 0) + " x its standard deviation over the seeds, " +
      fixed(gap_cfg.floor_deg, 2) +
      " deg), with the effects that explain it, found by rules on the runs' data "
      "(experiments/suite/notes.cpp, docs/suite.md): model limitation, metric definition, "
      "paper's missing detail, or unexplained. Where the paper gives a bound or a claim without "
      "a number, the line says how ours stands against it.";

  // Stills (seed 0 of the last point of each experiment) render on their own thread while
  // matplotlib draws; their notes follow the plots' as before.
  std::vector<std::string> stills(tabs.size()), still_notes;
  const int plot_procs =
      in.plots ? std::max(1, std::min<int>(in.plot_processes, static_cast<int>(jobs.size()))) : 0;
  if (in.progress && (in.plots || in.stills))
    in.progress->stage(in.plots && in.stills ? "plots and stills" : in.plots ? "plots" : "stills",
                       static_cast<size_t>(plot_procs) + (in.stills ? tabs.size() : 0), "parts");
  BackgroundThreads stills_thread;
  stills_thread.start([&] {
    const auto t_stills = std::chrono::steady_clock::now();
    std::error_code ec;
    if (in.stills && !fs::create_directories(out + "/stills", ec) && ec) {
      still_notes.push_back("no stills: cannot create " + out + "/stills: " + ec.message());
    } else if (in.stills) {
      sim::io::remove_stale_temporaries(out + "/stills");
      for (size_t k = 0; k < tabs.size(); ++k) {
        const Experiment& e = def.experiments[tabs[k].experiment];
        const SuiteRun* pick = nullptr;
        for (const auto& r : runs)
          if (r.experiment == tabs[k].experiment && r.seed_index == 0) pick = &r;
        if (!pick) continue;
        const std::string png = "stills/" + e.id + ".png";
        std::string why;
        if (render_run_still(out + "/" + pick->dir, def.still_time_s, out + "/" + png, why))
          stills[k] = png;
        else
          still_notes.push_back("no still for '" + e.id + "': " + why);
        if (in.progress) in.progress->step("still " + e.id);
      }
    } else {
      still_notes.push_back("stills were switched off (--no-stills)");
    }
    if (in.stills_s)
      *in.stills_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stills).count();
  });

  const auto t_plots = std::chrono::steady_clock::now();
  std::string plot_error;
  if (in.plots) {
    sim::io::write_file_atomically(out + "/plots/jobs.json",
                                   nlohmann::json{{"jobs", jobs}}.dump(1) + "\n");
    // matplotlib is the slow part: split the jobs over a few processes, the costliest first,
    // each to the one with the least work so far. A series job draws two figures of six axes
    // (about three lines jobs) and reads its run's series.csv (about one more per MB).
    const int procs = plot_procs;
    std::vector<std::string> cmds(procs), logs(procs);
    std::vector<int> rc(procs, 0);
    std::vector<std::pair<double, size_t>> cost;  // (work, job index)
    for (size_t i = 0; i < jobs.size(); ++i) {
      double w = 1.0;
      if (jobs[i].value("type", "") == "series") {
        std::error_code ec;
        const auto bytes = fs::file_size(out + "/" + jobs[i].value("csv", ""), ec);
        w = 3.0 + (ec ? 0.0 : static_cast<double>(bytes) * 1e-6);
      }
      cost.emplace_back(w, i);
    }
    std::stable_sort(cost.begin(), cost.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<nlohmann::json> parts(procs, nlohmann::json::array());
    std::vector<double> work(procs, 0.0);
    for (const auto& [w, i] : cost) {
      const size_t p = static_cast<size_t>(std::min_element(work.begin(), work.end()) - work.begin());
      parts[p].push_back(jobs[i]);
      work[p] += w;
    }
    for (int p = 0; p < procs; ++p) {
      const std::string file = out + "/plots/jobs_" + std::to_string(p) + ".json";
      sim::io::write_file_atomically(file, nlohmann::json{{"jobs", parts[p]}}.dump(1) + "\n");
      logs[p] = out + "/plots/plots_" + std::to_string(p) + ".log";
      cmds[p] = shell_quote(in.python) + " " + shell_quote(plots_script_path()) + " " +
                shell_quote(file) + " " + shell_quote(out) + " >" + shell_quote(logs[p]) + " 2>&1";
    }
    parallel_for(static_cast<size_t>(procs), procs, [&](size_t p) {
      rc[p] = std::system(cmds[p].c_str());
      if (in.progress) in.progress->step("plots " + std::to_string(p + 1) + "/" + std::to_string(procs));
    });
    for (int p = 0; p < procs && plot_error.empty(); ++p)
      if (rc[p] != 0)
        plot_error = "plotting failed (" + cmds[p] + "):\n" + read_tail(logs[p], 2000);
  } else {
    notes.push_back("plots were switched off (--no-plots)");
  }
  if (in.plots_s)
    *in.plots_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_plots).count();
  stills_thread.join();
  if (in.progress) in.progress->end_stage();
  if (!plot_error.empty()) throw SuiteError(plot_error);
  notes.insert(notes.end(), still_notes.begin(), still_notes.end());

  all_md += "## Notes and gaps\n\n" + gap_rule + "\n\n";
  {
    std::string last_table;
    for (const auto& g : gaps) {
      if (g.cell.table_title != last_table) {
        all_md += "\n### " + g.cell.table_title + "\n\n";
        last_table = g.cell.table_title;
      }
      all_md += "- " + g.line + "\n";
    }
    if (gaps.empty()) all_md += "No cell departs from the paper beyond its spread.\n";
    if (!notes.empty()) {
      all_md += "\n### Warnings\n\n";
      for (const auto& n : notes) all_md += "- " + n + "\n";
    }
  }
  sim::io::write_file_atomically(out + "/tables/tables.md", all_md);
  // index.html
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>armtwin experiment "
       "suite</title><style>"
    << kCss << "</style></head><body>\n";
  h << "<h1>armtwin: the paper's experiments on the simulated system</h1>\n";
  h << "<p>Revision <code>" << sim::io::markup_escaped(in.revision) << "</code>; " << in.seeds
    << " Monte Carlo seed(s) per run" << (in.short_run ? "; <b>short configuration</b>" : "")
    << "; " << runs.size() << " runs. Suite definition <code>"
    << sim::io::markup_escaped(fs::path(def.path).filename().string())
    << "</code>. Ours are mean &plusmn; standard deviation over the seeds"
    << (in.seeds > 1 ? "; the 95 % confidence interval of a mean is &plusmn; " +
                           fixed(ci95_half_width(1.0, in.seeds), 2) +
                           " &times; its standard deviation (Student's t, " +
                           std::to_string(in.seeds) + " seeds; summary.json: <code>ci95</code>)"
                     : std::string())
    << ". <i>Before</i> = "
       "Mahony alone, <i>after</i> = Mahony-EKF, as in the paper. Tables as Markdown and CSV: "
       "<a href=\"tables/tables.md\">tables/</a>; all figures: <a href=\"summary.json\">"
       "summary.json</a> (keys: docs/suite.md, run metrics: docs/metrics.md).</p>\n<ul>\n";
  for (size_t k = 0; k < tabs.size(); ++k) {
    const Experiment& e = def.experiments[tabs[k].experiment];
    h << "<li><a href=\"#" << sim::io::markup_escaped(e.id) << "\">" << sim::io::markup_escaped(e.title)
      << "</a>: " << sim::io::markup_escaped(tabs[k].headline) << "</li>\n";
  }
  if (in.algorithms) h << "<li><a href=\"#algorithms\">Algorithms side by side</a></li>\n";
  if (in.recordings)
    h << "<li><a href=\"#recordings\">Algorithms side by side on recordings</a></li>\n";
  if (in.ekf_sweep) h << "<li><a href=\"#ekf_sweep\">The EKF's effect over its R and Q</a></li>\n";
  h << "<li><a href=\"#notes\">Notes and gaps</a> (" << gaps.size()
    << " cells beyond their spread)</li>\n";
  h << "</ul>\n";
  for (size_t k = 0; k < tabs.size(); ++k) {
    const auto& et = tabs[k];
    const Experiment& e = def.experiments[et.experiment];
    h << "<h2 id=\"" << sim::io::markup_escaped(e.id) << "\">" << sim::io::markup_escaped(e.title) << "</h2>\n<p>"
      << sim::io::markup_escaped(et.description) << "</p>\n";
    for (const auto& t : et.tables) h << t.html();
    if (in.plots) {
      h << "<div class=\"grid\">\n";
      for (const auto& p : exp_plots[k])
        h << "<img src=\"" << sim::io::markup_escaped(p) << "\" alt=\"" << sim::io::markup_escaped(p) << "\">\n";
      h << "</div>\n";
    }
    if (!stills[k].empty())
      h << "<p><b>Still</b> (true pose opaque, estimate after correction as the translucent "
           "ghost):<br><img src=\""
        << sim::io::markup_escaped(stills[k]) << "\" alt=\"still of " << sim::io::markup_escaped(e.id) << "\"></p>\n";
    else
      h << "<p class=\"gap\">No still for this experiment (see the notes).</p>\n";
    if (in.plots) {
      h << "<details><summary>Time series (seed index 0 of each point; with --short of the first "
           "point only): truth, before, after, "
           "and their errors</summary><div class=\"grid\">\n";
      for (const auto& p : exp_series_plots[k])
        h << "<img src=\"" << sim::io::markup_escaped(p) << "\" alt=\"" << sim::io::markup_escaped(p) << "\">\n";
      h << "</div></details>\n";
    }
    h << "<details><summary>Runs</summary><ul>\n";
    for (const auto& r : runs) {
      if (r.experiment != et.experiment) continue;
      h << "<li><code>" << sim::io::markup_escaped(r.dir) << "</code> (seed " << r.seed << "): <a href=\""
        << sim::io::markup_escaped(r.dir) << "/scenario.toml\">scenario.toml</a>, <a href=\""
        << sim::io::markup_escaped(r.dir) << "/metrics.json\">metrics.json</a>, <a href=\""
        << sim::io::markup_escaped(r.dir) << "/series.csv\">series.csv</a></li>\n";
    }
    h << "</ul></details>\n";

    nlohmann::json ej;
    ej["id"] = e.id;
    ej["title"] = e.title;
    ej["description"] = et.description;
    ej["headline"] = et.headline;
    ej["tables"] = nlohmann::json::array();
    for (const auto& t : et.tables) ej["tables"].push_back(t.json());
    ej["plots"] = in.plots ? exp_plots[k] : std::vector<std::string>{};
    ej["series_plots"] = in.plots ? exp_series_plots[k] : std::vector<std::string>{};
    ej["still"] = stills[k].empty() ? nlohmann::json(nullptr) : nlohmann::json(stills[k]);
    ej["runs"] = nlohmann::json::array();
    for (const auto& r : runs)
      if (r.experiment == et.experiment)
        ej["runs"].push_back({{"dir", r.dir},
                              {"point", e.points[r.point].label},
                              {"seed_index", r.seed_index},
                              {"seed", r.seed}});
    summary["experiments"].push_back(ej);
  }
  if (in.algorithms) {
    const Table& t = *in.algorithms;
    h << "<h2 id=\"algorithms\">Algorithms side by side</h2>\n" << t.html();
    nlohmann::json aj;
    aj["table"] = t.json();
    aj["runs"] = nlohmann::json::array();
    h << "<details><summary>Runs</summary><ul>\n";
    if (in.algorithm_runs)
      for (const auto& r : *in.algorithm_runs) {
        const Experiment& e = def.experiments[r.experiment];
        h << "<li><code>" << sim::io::markup_escaped(r.dir) << "</code> (seed " << r.seed << "): <a href=\""
          << sim::io::markup_escaped(r.dir) << "/scenario.toml\">scenario.toml</a>, <a href=\""
          << sim::io::markup_escaped(r.dir) << "/metrics.json\">metrics.json</a></li>\n";
        aj["runs"].push_back({{"dir", r.dir},
                              {"algorithm", r.algorithm},
                              {"experiment", e.id},
                              {"point", e.points[r.point].label},
                              {"seed_index", r.seed_index},
                              {"seed", r.seed}});
      }
    h << "</ul></details>\n";
    summary["algorithms"] = aj;
  }
  if (in.recordings) {
    h << "<h2 id=\"recordings\">Algorithms side by side on recordings</h2>\n"
      << in.recordings->html();
    summary["recordings"] = in.recordings->json();
  }
  if (in.ekf_sweep) {
    h << "<h2 id=\"ekf_sweep\">The EKF's effect: overshoot and noise over its R and Q</h2>\n"
      << "<p>The stepper rig's runs (every axis and seed) replayed with the firmware's EKF at "
         "each R (ekf_r0) and Q (ekf_q) of the grid, Mahony unchanged: the exercised angle's "
         "overshoot past its own settled value after each move, and the standard deviation of "
         "its error in the scoring window, after minus before, mean &plusmn; std over the runs. "
         "<i>Beyond the seed spread</i>: the mean paired change exceeds twice its standard "
         "error. Table: <a href=\"tables/ekf_sweep.md\">tables/ekf_sweep.md</a>, "
         "<a href=\"tables/ekf_sweep.csv\">.csv</a>.</p>\n<p><b>"
      << sim::io::markup_escaped(sweep["statement"].get<std::string>()) << "</b></p>\n";
    if (in.plots)
      h << "<img src=\"plots/ekf_sweep.png\" alt=\"EKF sweep\" style=\"max-width:100%\">\n";
    h << "<table><tr><th>R [rad²]</th><th>Q [rad²/s]</th><th>overshoot after [°]</th><th>change "
         "[°]</th><th>error std after [°]</th><th>change [°]</th><th>lowers overshoot / "
         "std</th></tr>\n";
    auto pm = [](const nlohmann::json& v, int digits) {
      return fixed(v[0].get<double>(), digits) + " ± " + fixed(v[1].get<double>(), digits);
    };
    auto sci = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.3g", v);
      return std::string(b);
    };
    for (const auto& c : sweep["cells"]) {
      h << "<tr><td>" << sci(c["r0_rad2"].get<double>())
        << (c["default"].get<bool>() ? " (default)" : "") << "</td><td>"
        << sci(c["q_rad2_s"].get<double>()) << "</td><td>"
        << pm(c["overshoot_after_deg"], 3) << "</td><td>" << pm(c["overshoot_change_deg"], 3)
        << "</td><td>" << pm(c["std_after_deg"], 4) << "</td><td>" << pm(c["std_change_deg"], 4)
        << "</td><td>" << (c["lowers_overshoot"].get<bool>() ? "yes" : "no") << " / "
        << (c["lowers_std"].get<bool>() ? "yes" : "no") << "</td></tr>\n";
    }
    h << "</table>\n";
    nlohmann::json sj = sweep;
    sj.erase("markdown");
    summary["ekf_sweep"] = sj;
  }
  h << "<h2 id=\"notes\">Notes and gaps</h2>\n<p>" << sim::io::markup_escaped(gap_rule) << "</p>\n";
  {
    std::string last_table;
    bool open = false;
    for (const auto& g : gaps) {
      if (g.cell.table_title != last_table) {
        if (open) h << "</ul>\n";
        h << "<h3>" << sim::io::markup_escaped(g.cell.table_title) << "</h3>\n<ul>\n";
        last_table = g.cell.table_title;
        open = true;
      }
      h << "<li>" << sim::io::markup_escaped(g.line.substr(g.cell.table_title.size() + 3)) << "</li>\n";
    }
    if (open) h << "</ul>\n";
    if (gaps.empty()) h << "<p>No cell departs from the paper beyond its spread.</p>\n";
  }
  if (!notes.empty()) {
    h << "<h3>Warnings</h3>\n<ul>\n";
    for (const auto& n : notes) h << "<li>" << sim::io::markup_escaped(n) << "</li>\n";
    h << "</ul>\n";
  }
  h << "</body></html>\n";
  summary["notes"] = notes;
  summary["gap_rule"] = {{"spread_factor", gap_cfg.spread_factor},
                         {"floor_deg", gap_cfg.floor_deg},
                         {"singular_pitch_deg", gap_cfg.singular_pitch_deg}};
  summary["gaps"] = nlohmann::json::array();
  for (const auto& g : gaps) summary["gaps"].push_back(g.json());
  sim::io::write_file_atomically(out + "/summary.json", summary.dump(2) + "\n");
  sim::io::write_file_atomically(out + "/index.html", h.str());
  return summary;
}

}  // namespace armtwin::experiments::suite
