#include "experiments/tuning/tune_outputs.hpp"

#include "experiments/tuning/params.hpp"

#include <algorithm>
#include <cstdio>

namespace armtwin::experiments::tuning {

std::string format_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string trace_csv(const TuneDefinition& def, const std::vector<TraceRow>& rows) {
  std::string s = "index,phase";
  for (const auto& p : def.params) {
    s += ",";
    s += param_column(p.key);
  }
  s += ",objective,total_rms_deg,heading_rms_deg,inclination_rms_deg,worst_deg\n";
  for (const auto& r : rows) {
    s += std::to_string(r.index) + "," + r.phase;
    for (size_t i = 0; i < def.params.size(); ++i) {
      s += ",";
      s += format_number(to_value(def.params[i], r.eval.u[i]));
    }
    s += ",";
    s += format_number(r.eval.objective);
    for (double e : r.eval.extra) {
      s += ",";
      s += format_number(e);
    }
    s += "\n";
  }
  return s;
}

std::vector<SensitivityProbe> sensitivity_probes(const TuneDefinition& def,
                                                 const std::vector<double>& best_u) {
  std::vector<SensitivityProbe> out;
  for (size_t d = 0; d < def.params.size(); ++d) {
    // An interval of the unit cube around the optimum, shifted inside the bounds, plus the
    // optimum itself.
    const double span = def.sensitivity_span;
    const double lo = std::clamp(best_u[d] - span, 0.0, std::max(0.0, 1.0 - 2.0 * span));
    const double hi = std::min(1.0, lo + 2.0 * span);
    std::vector<double> us{best_u[d]};
    for (int k = 0; k < def.sensitivity_points; ++k)
      us.push_back(lo + (hi - lo) * k / (def.sensitivity_points - 1));
    std::sort(us.begin(), us.end());
    us.erase(std::unique(us.begin(), us.end()), us.end());
    for (double x : us) {
      std::vector<double> u = best_u;
      u[d] = x;
      out.push_back({d, std::move(u)});
    }
  }
  return out;
}

std::string sensitivity_csv(const TuneDefinition& def, const std::vector<SensitivityProbe>& probes,
                            const Journal& journal, const std::vector<double>& best_u) {
  std::string csv =
      "param,unit,value,objective,total_rms_deg,heading_rms_deg,inclination_rms_deg,"
      "worst_deg,is_optimum\n";
  for (const SensitivityProbe& probe : probes) {
    const Evaluation& e = *journal.find(probe.u);
    const size_t d = probe.dim;
    csv += def.params[d].key + "," + param_unit(def.params[d].key) + "," +
           format_number(to_value(def.params[d], probe.u[d])) + "," +
           format_number(e.objective);
    for (double x : e.extra) {
      csv += ",";
      csv += format_number(x);
    }
    csv += std::string(",") + (probe.u[d] == best_u[d] ? "1" : "0") + "\n";
  }
  return csv;
}

std::vector<std::string> bound_warnings(const TuneDefinition& def,
                                        const std::vector<double>& best_u) {
  std::vector<std::string> out;
  for (size_t i = 0; i < def.params.size() && i < best_u.size(); ++i) {
    const ParamSpec& p = def.params[i];
    const bool low = best_u[i] <= kBoundTolerance;
    const bool high = best_u[i] >= 1.0 - kBoundTolerance;
    if (!low && !high) continue;
    out.push_back(p.key + " = " + format_number(to_value(p, best_u[i])) + " sits on the " +
                  (low ? "lower" : "upper") + " limit of its range [" + format_number(p.min) +
                  ", " + format_number(p.max) + "]: the best value may lie " +
                  (low ? "below" : "above") + " it; widen the range if the parameter allows");
  }
  return out;
}

std::string best_toml(const TuneDefinition& def, const TuneResult& rep,
                      const fusion::FilterSettings<float>& best) {
  std::string toml = "# armtwin tune " + def.path + ": best of " +
                     std::to_string(rep.result.trace.size()) + " evaluated points\n";
  const std::string output =
      def.algorithm == fusion::Algorithm::kMahonyEkf
          ? std::string(kMethodKeys[def.objective.method]) + " the EKF"
          : std::string(fusion::algorithmName(def.algorithm)) + "'s estimate";
  toml += "# objective (" + output + "): train " + format_number(rep.train_best) + " (defaults " +
          format_number(rep.train_default) + "), held-out " + format_number(rep.held_out_best) +
          " (defaults " + format_number(rep.held_out_default) + ")\n";
  for (const auto& w : rep.bound_warnings) toml += "# warning: " + w + "\n";
  toml += "# paste into a scenario's [fusion] table, or pass with --fusion\n[fusion]\n";
  if (def.algorithm != fusion::Algorithm::kMahonyEkf)
    toml += std::string("algorithm = \"") + fusion::algorithmName(def.algorithm) + "\"\n";
  toml += fusion_table_lines(def.params, best);
  return toml;
}

std::string scores_csv(const std::vector<EntryScore>& entries) {
  std::string csv = "set,scenario,seed,objective_default,objective_best\n";
  for (const auto& e : entries)
    csv += e.set + "," + e.name + "," + e.seed + "," + format_number(e.objective_default) + "," +
           format_number(e.objective_best) + "\n";
  return csv;
}

void print_summary(const TuneDefinition& def, const TuneResult& rep, bool has_held_out,
                   const std::string& out_dir) {
  std::printf("tune %s: %zu points (%d evaluated now), best objective %.6g\n", def.name.c_str(),
              rep.result.trace.size(), rep.result.evaluated, rep.train_best);
  for (size_t i = 0; i < def.params.size(); ++i)
    std::printf("  %-18s %.6g\n", def.params[i].key.c_str(), rep.best_values[i]);
  for (const auto& w : rep.bound_warnings) std::printf("  warning: %s\n", w.c_str());
  std::printf("  train:    %.6g (defaults %.6g)\n", rep.train_best, rep.train_default);
  if (has_held_out)
    std::printf("  held-out: %.6g (defaults %.6g)%s\n", rep.held_out_best, rep.held_out_default,
                rep.held_out_best > rep.held_out_default
                    ? "  <- worse than the defaults on held-out data: over-fitting"
                    : "");
  for (const auto& e : rep.entries)
    std::printf("    %-8s %-40s %.6g (defaults %.6g)\n", e.set == "train" ? "train" : "held-out",
                (e.seed.empty() ? e.name : e.name + " seed " + e.seed).c_str(), e.objective_best,
                e.objective_default);
  std::printf("wrote %s, trace.csv, sensitivity.csv/.png, scores.csv, journal.tsv in %s\n",
              rep.best_file.c_str(), out_dir.c_str());
}

}  // namespace armtwin::experiments::tuning
