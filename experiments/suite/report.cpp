#include "experiments/suite/report.hpp"

#include "sim/io/text_io.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace armtwin::experiments::suite {
namespace fs = std::filesystem;
namespace {

std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    if (c == '\'')
      o += "'\\''";
    else
      o += c;
  }
  return o + "'";
}

std::string read_tail(const std::string& path, size_t max_chars) {
  std::ifstream in(path);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s.size() > max_chars ? s.substr(s.size() - max_chars) : s;
}

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      o += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!o.empty() && o.back() != '_')
      o += '_';
  }
  while (!o.empty() && o.back() == '_') o.pop_back();
  return o.empty() ? "point" : o;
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
  const auto can_plot = [](const std::string& py) {
    const std::string imp = shell_quote(py) +
                            " -c 'import matplotlib; matplotlib.use(\"Agg\"); "
                            "import matplotlib.pyplot' >/dev/null 2>&1";
    return std::system(imp.c_str()) == 0;
  };
  const std::string probe = "command -v " + shell_quote(python) + " >/dev/null 2>&1";
  if (std::system(probe.c_str()) != 0)
    throw SuiteError("'" + python +
                     "' not found on PATH: the suite's plots need python3 with matplotlib "
                     "(Debian: apt install python3-matplotlib), or run with --no-plots");
  if (can_plot(python)) return python;
  // A python3 earlier on PATH (pyenv, a venv) may lack the system's matplotlib: Debian's
  // python3-matplotlib belongs to /usr/bin/python3.
  const std::string debian = "/usr/bin/python3";
  if (python == "python3" && fs::exists(debian) && can_plot(debian)) return debian;
  throw SuiteError("'" + python +
                   "' cannot import matplotlib (Debian: apt install python3-matplotlib, which "
                   "serves /usr/bin/python3), or run with --no-plots");
}

std::string plots_script_path() {
  if (fs::exists("experiments/report/plots.py")) return "experiments/report/plots.py";
  return std::string(ARMTWIN_SOURCE_DIR) + "/experiments/report/plots.py";
}

nlohmann::json write_report(const ReportInputs& in, std::vector<std::string>& notes) {
  const SuiteDefinition& def = *in.def;
  const auto& runs = *in.runs;
  const auto& tabs = *in.tables;
  const std::string& out = in.out_dir;
  fs::create_directories(out + "/tables");
  fs::create_directories(out + "/plots");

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
            (in.short_run ? ", short configuration" : "") + ".\n\n";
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
      if (in.short_run && r.point != 0) continue;  // short: the first point's only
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
  for (const Table* t : {in.algorithms, in.recordings}) {
    if (!t) continue;
    sim::io::write_file_atomically(out + "/tables/" + t->id + ".md", t->markdown());
    sim::io::write_file_atomically(out + "/tables/" + t->id + ".csv", t->csv());
    all_md += "## " + t->title + "\n\n" + t->markdown() + "\n";
  }
  sim::io::write_file_atomically(out + "/tables/tables.md", all_md);

  const auto t_plots = std::chrono::steady_clock::now();
  if (in.plots) {
    sim::io::write_file_atomically(out + "/plots/jobs.json",
                                   nlohmann::json{{"jobs", jobs}}.dump(1) + "\n");
    // matplotlib is the slow part: split the jobs over a few processes, dealt round-robin.
    const int procs = std::max(1, std::min<int>(in.plot_processes, static_cast<int>(jobs.size())));
    std::vector<std::string> cmds(procs), logs(procs);
    std::vector<int> rc(procs, 0);
    for (int p = 0; p < procs; ++p) {
      nlohmann::json part = nlohmann::json::array();
      for (size_t i = static_cast<size_t>(p); i < jobs.size(); i += procs) part.push_back(jobs[i]);
      const std::string file = out + "/plots/jobs_" + std::to_string(p) + ".json";
      sim::io::write_file_atomically(file, nlohmann::json{{"jobs", part}}.dump(1) + "\n");
      logs[p] = out + "/plots/plots_" + std::to_string(p) + ".log";
      cmds[p] = shell_quote(in.python) + " " + shell_quote(plots_script_path()) + " " +
                shell_quote(file) + " " + shell_quote(out) + " >" + shell_quote(logs[p]) + " 2>&1";
    }
    std::vector<std::thread> th;
    for (int p = 0; p < procs; ++p)
      th.emplace_back([&, p] { rc[p] = std::system(cmds[p].c_str()); });
    for (auto& t : th) t.join();
    for (int p = 0; p < procs; ++p)
      if (rc[p] != 0)
        throw SuiteError("plotting failed (" + cmds[p] + "):\n" + read_tail(logs[p], 2000));
  } else {
    notes.push_back("plots were switched off (--no-plots)");
  }

  const auto t_stills = std::chrono::steady_clock::now();
  if (in.plots_s) *in.plots_s = std::chrono::duration<double>(t_stills - t_plots).count();
  // Stills: seed 0 of the last point of each experiment.
  std::vector<std::string> stills(tabs.size());
  if (in.stills) {
    fs::create_directories(out + "/stills");
    for (size_t k = 0; k < tabs.size(); ++k) {
      const Experiment& e = def.experiments[tabs[k].experiment];
      const RunRecord* pick = nullptr;
      for (const auto& r : runs)
        if (r.experiment == tabs[k].experiment && r.seed_index == 0) pick = &r;
      if (!pick) continue;
      const std::string png = "stills/" + e.id + ".png";
      std::string why;
      if (render_run_still(out + "/" + pick->dir, def.still_time_s, out + "/" + png, why))
        stills[k] = png;
      else
        notes.push_back("no still for '" + e.id + "': " + why);
    }
  } else {
    notes.push_back("stills were switched off (--no-stills)");
  }

  if (in.stills_s)
    *in.stills_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stills).count();
  // index.html
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>armtwin experiment "
       "suite</title><style>"
    << kCss << "</style></head><body>\n";
  h << "<h1>armtwin: the paper's experiments on the simulated system</h1>\n";
  h << "<p>Revision <code>" << html_escape(in.revision) << "</code>; " << in.seeds
    << " Monte Carlo seed(s) per run" << (in.short_run ? "; <b>short configuration</b>" : "")
    << "; " << runs.size() << " runs. Suite definition <code>"
    << html_escape(fs::path(def.path).filename().string())
    << "</code>. Ours are mean &plusmn; standard deviation over the seeds. <i>Before</i> = "
       "Mahony alone, <i>after</i> = Mahony-EKF, as in the paper. Tables as Markdown and CSV: "
       "<a href=\"tables/tables.md\">tables/</a>; all figures: <a href=\"summary.json\">"
       "summary.json</a> (keys: docs/suite.md, run metrics: docs/metrics.md).</p>\n<ul>\n";
  for (size_t k = 0; k < tabs.size(); ++k) {
    const Experiment& e = def.experiments[tabs[k].experiment];
    h << "<li><a href=\"#" << html_escape(e.id) << "\">" << html_escape(e.title)
      << "</a>: " << html_escape(tabs[k].headline) << "</li>\n";
  }
  if (in.algorithms) h << "<li><a href=\"#algorithms\">Algorithms side by side</a></li>\n";
  if (in.recordings)
    h << "<li><a href=\"#recordings\">Algorithms side by side on recordings</a></li>\n";
  if (!notes.empty()) h << "<li><a href=\"#notes\">Notes and gaps</a></li>\n";
  h << "</ul>\n";
  for (size_t k = 0; k < tabs.size(); ++k) {
    const auto& et = tabs[k];
    const Experiment& e = def.experiments[et.experiment];
    h << "<h2 id=\"" << html_escape(e.id) << "\">" << html_escape(e.title) << "</h2>\n<p>"
      << html_escape(et.description) << "</p>\n";
    for (const auto& t : et.tables) h << t.html();
    if (in.plots) {
      h << "<div class=\"grid\">\n";
      for (const auto& p : exp_plots[k])
        h << "<img src=\"" << html_escape(p) << "\" alt=\"" << html_escape(p) << "\">\n";
      h << "</div>\n";
    }
    if (!stills[k].empty())
      h << "<p><b>Still</b> (true pose opaque, estimate after correction as the translucent "
           "ghost):<br><img src=\""
        << html_escape(stills[k]) << "\" alt=\"still of " << html_escape(e.id) << "\"></p>\n";
    else
      h << "<p class=\"gap\">No still for this experiment (see the notes).</p>\n";
    if (in.plots) {
      h << "<details><summary>Time series (seed index 0 of each point; with --short of the first "
           "point only): truth, before, after, "
           "and their errors</summary><div class=\"grid\">\n";
      for (const auto& p : exp_series_plots[k])
        h << "<img src=\"" << html_escape(p) << "\" alt=\"" << html_escape(p) << "\">\n";
      h << "</div></details>\n";
    }
    h << "<details><summary>Runs</summary><ul>\n";
    for (const auto& r : runs) {
      if (r.experiment != et.experiment) continue;
      h << "<li><code>" << html_escape(r.dir) << "</code> (seed " << r.seed << "): <a href=\""
        << html_escape(r.dir) << "/scenario.toml\">scenario.toml</a>, <a href=\""
        << html_escape(r.dir) << "/metrics.json\">metrics.json</a>, <a href=\""
        << html_escape(r.dir) << "/series.csv\">series.csv</a></li>\n";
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
        h << "<li><code>" << html_escape(r.dir) << "</code> (seed " << r.seed << "): <a href=\""
          << html_escape(r.dir) << "/scenario.toml\">scenario.toml</a>, <a href=\""
          << html_escape(r.dir) << "/metrics.json\">metrics.json</a></li>\n";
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
  if (!notes.empty()) {
    h << "<h2 id=\"notes\">Notes and gaps</h2>\n<ul>\n";
    for (const auto& n : notes) h << "<li>" << html_escape(n) << "</li>\n";
    h << "</ul>\n";
  }
  h << "</body></html>\n";
  summary["notes"] = notes;
  sim::io::write_file_atomically(out + "/summary.json", summary.dump(2) + "\n");
  sim::io::write_file_atomically(out + "/index.html", h.str());
  return summary;
}

}  // namespace armtwin::experiments::suite
