#include "experiments/suite/notes.hpp"

#include "experiments/suite/text.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <numbers>

namespace armtwin::experiments::suite {
namespace {

std::string join(const std::vector<std::string>& v, const std::string& none) {
  if (v.empty()) return none;
  std::string o;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) o += i + 1 == v.size() ? " and " : ", ";
    o += v[i];
  }
  return o;
}

const char* node_name(int n) {
  return n == 0 ? "upper arm" : n == 1 ? "forearm" : "node";
}

double stat_threshold(double std, const NotesConfig& cfg) {
  return std::max(cfg.spread_factor * std, cfg.floor_deg);
}

// The paper's named error sources the scenario models and lacks.
void source_lists(const PaperComparison& c, std::vector<std::string>& modelled,
                  std::vector<std::string>& lacking) {
  modelled = c.sources.wear_detail;
  for (const auto& d : c.sources.disturbances) modelled.push_back("world disturbance: " + d);
  for (const char* s : {"mounting misalignment", "soft tissue", "strap slip"})
    if (std::find(c.sources.wear.begin(), c.sources.wear.end(), s) == c.sources.wear.end())
      lacking.push_back(s);
  if (c.kind == Kind::kGoniometer) lacking.push_back("the joint ruler's reading of the set angle");
}

Effect singularity(const PaperComparison& c) {
  const double p = c.true_pitch_max_deg;
  const double gain = 1.0 / std::cos(std::min(p, 89.9) * std::numbers::pi / 180.0);
  std::string t = std::string("z-y-x Euler singularity: the ") + node_name(c.node) +
                  "'s true pitch reaches " + fixed(p, 0) +
                  " deg, where roll and yaw turn about nearly the same axis and only their "
                  "combination is well defined; a small tilt error of the estimate moves each of "
                  "them by up to 1/cos(pitch) = " +
                  fixed(gain, 1) + "x";
  if (std::isfinite(c.total_rms_deg))
    t += "; the node's quaternion error, which has no singularity, is " +
         fixed(c.total_rms_deg, 2) +
         " deg RMS (total; the heading/inclination split is tabled beside)";
  return {"metric definition", t};
}

Effect ekf_smooths(const PaperComparison& c, double before, double after) {
  std::string t =
      "with H = I and Mahony's Euler angles as its only measurement the EKF can only "
      "smooth Mahony's output, not remove its error: ours before " +
      fixed(before, c.digits) + ", after " + fixed(after, c.digits) + " deg";
  if (std::isfinite(c.paper_other) && std::isfinite(c.paper)) {
    const double pb = c.method == kBefore ? c.paper : c.paper_other;
    const double pa = c.method == kBefore ? c.paper_other : c.paper;
    t += ", while the paper's EKF moves the value from " + fixed(pb, 2) + " to " + fixed(pa, 2) +
         " deg, by a step the paper does not explain (its EKF's parameters are not given)";
  }
  return {"model limitation", t};
}

}  // namespace

ErrorSources error_sources_of(const Scenario& sc) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  ErrorSources s;
  if (sc.wear) {
    const sim::world::WearParams& w = *sc.wear;
    s.worn = true;
    s.calibrated_on_table = w.calibration == sim::world::CalibrationPose::kTable;
    if (w.misalignment_std_rad > 0.0) {
      s.wear.push_back("mounting misalignment");
      s.wear_detail.push_back("mounting misalignment (" + fixed(w.misalignment_std_rad * kDeg, 1) +
                              " deg, 1 sigma per angle, drawn per seed)");
    }
    if (w.tissue.enabled && (w.tissue.rotation || w.tissue.translation)) {
      s.wear.push_back("soft tissue");
      s.wear_detail.push_back("soft tissue (" + fixed(w.tissue.frequency_hz, 0) + " Hz, damping " +
                              fixed(w.tissue.damping_ratio, 2) + ")");
    }
    if (w.slip_rate_rad_s != 0.0 || !w.slips.empty()) {
      s.wear.push_back("strap slip");
      s.wear_detail.push_back("strap slip");
    }
  }
  const auto& d = sc.disturbances;
  if (!d.dipoles.empty()) s.disturbances.push_back("magnets near the arm");
  if (!d.attached_magnets.empty()) s.disturbances.push_back("a magnet on the node");
  if (!d.gradients.empty()) s.disturbances.push_back("field gradient");
  if (!d.tapping.empty()) s.disturbances.push_back("tapping");
  if (!d.vibration.empty()) s.disturbances.push_back("vibration");
  s.level_calibration = sc.source["fusion"]["level_calibration"].value_or(false);
  return s;
}

double flag_threshold(const PaperComparison& c, const NotesConfig& cfg) {
  if (c.claim == Claim::kLowerAfter) return stat_threshold(std::max(c.ours_std, c.other_std), cfg);
  return stat_threshold(c.ours_std, cfg);
}

bool is_flagged(const PaperComparison& c, const NotesConfig& cfg) {
  if (!std::isfinite(c.ours_mean)) return false;
  const double thr = flag_threshold(c, cfg);
  switch (c.claim) {
    case Claim::kValue:
      return std::isfinite(c.paper) && std::abs(c.ours_mean - c.paper) > thr;
    case Claim::kBound:
      return std::isfinite(c.paper) && c.ours_mean - c.paper > thr;
    case Claim::kLowerAfter:
      return std::isfinite(c.other_mean) && c.other_mean - c.ours_mean <= thr;
  }
  return false;
}

std::vector<Effect> explain(const PaperComparison& c, const NotesConfig& cfg) {
  std::vector<Effect> out;
  const bool euler_roll_yaw = c.angle == 0 || c.angle == 2;
  const bool singular = euler_roll_yaw && std::isfinite(c.true_pitch_max_deg) &&
                        c.true_pitch_max_deg >= cfg.singular_pitch_deg;
  std::vector<std::string> modelled, lacking;
  source_lists(c, modelled, lacking);

  if (c.claim == Claim::kLowerAfter) {
    out.push_back(ekf_smooths(c, c.other_mean, c.ours_mean));
    out.push_back({"paper's missing detail",
                   "the paper shows this only as a figure, without numbers or its EKF's Q and R, "
                   "so the parameter set behind its claim is unknown"});
    return out;
  }

  const double err_ours = c.ours_mean - c.reference;
  const double err_paper = c.paper - c.reference;
  const bool closer = std::abs(err_ours) < std::abs(err_paper);

  if (singular && !closer) out.push_back(singularity(c));
  if (closer && c.claim == Claim::kValue) {
    std::string t = "ours is " + fixed(std::abs(err_paper) - std::abs(err_ours), 2) +
                    " deg closer to the truth than the paper's: of the error sources the paper "
                    "names, the scenario models " +
                    join(modelled, "none") + " and lacks " + join(lacking, "none");
    if (c.sources.level_calibration && !c.sources.calibrated_on_table)
      t += "; the nodes calibrate in place, level at the start pose, the pose the true angles "
           "are measured from (level_calibration), so the calibration removes the offsets there";
    out.push_back({"model limitation", t});
    if (c.kind == Kind::kGoniometer)
      out.push_back({"paper's missing detail",
                     "its set angles are read with a joint ruler on a worn arm and that reading's "
                     "error is not given; ours are the simulated pose's exact angles"});
  }
  if (c.kind == Kind::kElbow)
    out.push_back({"metric definition",
                   "the paper does not define its offset angle; ours is the RMS of estimate - "
                   "truth of that Euler angle over the run, holds included"});
  if (c.method >= 0 && std::isfinite(c.other_mean) && std::isfinite(c.paper_other)) {
    const double thr = stat_threshold(std::max(c.ours_std, c.other_std), cfg);
    if (std::abs(c.ours_mean - c.other_mean) <= thr && std::abs(c.paper - c.paper_other) > thr) {
      const double before = c.method == kBefore ? c.ours_mean : c.other_mean;
      const double after = c.method == kBefore ? c.other_mean : c.ours_mean;
      out.push_back(ekf_smooths(c, before, after));
    }
  }
  // The error follows the seeds' own misalignment draws: a few draws of a zero-mean spread need
  // not average zero.
  const bool follows_draws =
      std::isfinite(c.misalignment_mean_deg) &&
      std::abs(err_ours - c.misalignment_mean_deg) <=
          stat_threshold(std::max(c.ours_std, c.misalignment_std_deg), cfg) &&
      std::abs(c.misalignment_mean_deg) > stat_threshold(0.0, cfg);
  if (follows_draws)
    out.push_back({"model limitation",
                   "ours follows the mounting misalignment drawn for these seeds: the draws of "
                   "this angle average " +
                       fixed(c.misalignment_mean_deg, 2) + " deg (std " +
                       fixed(c.misalignment_std_deg, 2) + " over " + std::to_string(c.ours_n) +
                       " seeds), ours sits " + fixed(err_ours, 2) +
                       " deg from the truth; more seeds average the draws towards zero"});
  if (!closer && !singular && !modelled.empty() && !follows_draws) {
    // Zero-mean per-seed draws spread ours about the truth; a bias beyond that spread is not
    // theirs.
    if (std::abs(err_ours) > cfg.spread_factor * c.ours_std && c.ours_n > 1)
      out.push_back({"unexplained",
                     "ours sits " + fixed(err_ours, 2) + " deg from the truth consistently over " +
                         std::to_string(c.ours_n) + " seeds (std " + fixed(c.ours_std, 2) +
                         "), more than the zero-mean per-seed draws of " + join(modelled, "") +
                         " account for; no rule names the cause"});
    else
      out.push_back({"paper's missing detail",
                     "ours is further from the truth than the paper's within its seed spread; "
                     "the scenario models " +
                         join(modelled, "") +
                         ", whose per-seed draws set this error, while the paper does not say "
                         "how well its nodes sat on the arm"});
  }
  if (out.empty())
    out.push_back({"unexplained",
                   std::string("no rule explains it: ours is ") +
                       (closer ? "closer to" : "further from") + " the truth than the paper's by " +
                       fixed(std::abs(std::abs(err_ours) - std::abs(err_paper)), 2) + " deg"});
  return out;
}

nlohmann::json GapNote::json() const {
  const char* claims[3] = {"value", "bound", "lower_after"};
  nlohmann::json e = nlohmann::json::array();
  for (const auto& x : effects) e.push_back({{"category", x.category}, {"text", x.text}});
  nlohmann::json j = {
      {"table", cell.table_id},
      {"row", cell.row},
      {"column", cell.column},
      {"claim", claims[static_cast<int>(cell.claim)]},
      {"ours", {{"mean", cell.ours_mean}, {"std", cell.ours_std}, {"n", cell.ours_n}}},
      {"difference", difference},
      {"threshold", threshold},
      {"effects", e},
      {"line", line}};
  if (cell.claim == Claim::kLowerAfter)
    j["before"] = {{"mean", cell.other_mean}, {"std", cell.other_std}};
  else
    j["paper"] = cell.paper;
  return j;
}

std::vector<GapNote> gap_notes(const std::vector<PaperComparison>& cells, const NotesConfig& cfg) {
  std::vector<GapNote> out;
  for (const auto& c : cells) {
    if (!is_flagged(c, cfg)) continue;
    GapNote g;
    g.cell = c;
    g.threshold = flag_threshold(c, cfg);
    g.effects = explain(c, cfg);
    const int dg = c.digits;
    const std::string ours = fixed(c.ours_mean, dg) + " ± " + fixed(c.ours_std, dg);
    std::string l = c.table_title + " - " + c.row + ", " + c.column + ": ";
    switch (c.claim) {
      case Claim::kValue:
        g.difference = c.ours_mean - c.paper;
        l += "ours " + ours + " vs the paper's " + fixed(c.paper, dg) + " (|difference| " +
             fixed(std::abs(g.difference), dg) + " > " + fixed(g.threshold, dg) + ")";
        break;
      case Claim::kBound:
        g.difference = c.ours_mean - c.paper;
        l += "ours " + ours + " vs the paper's bound " + fixed(c.paper, dg) + " (over by " +
             fixed(g.difference, dg) + " > " + fixed(g.threshold, dg) + ")";
        break;
      case Claim::kLowerAfter:
        g.difference = c.other_mean - c.ours_mean;
        l += "the paper: lower after the EKF; ours after " + ours + " vs before " +
             fixed(c.other_mean, dg) + " ± " + fixed(c.other_std, dg) + " (lower by " +
             fixed(g.difference, dg) + ", not more than " + fixed(g.threshold, dg) + ")";
        break;
    }
    l += ".";
    for (const auto& e : g.effects) l += " " + e.category + ": " + e.text + ".";
    g.line = l;
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace armtwin::experiments::suite
