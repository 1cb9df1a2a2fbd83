#include "experiments/suite/tables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace armtwin::experiments::suite {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

size_t experiment_index(const SuiteDefinition& def, const std::string& id) {
  for (size_t i = 0; i < def.experiments.size(); ++i)
    if (def.experiments[i].id == id) return i;
  ADD_FAILURE() << "no experiment " << id;
  return 0;
}

size_t column(const Table& t, const std::string& name) {
  for (size_t i = 0; i < t.columns.size(); ++i)
    if (t.columns[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(PaperTables, GivenTheGoniometerAnglesThenThePapersTableNumbers) {
  // The paper: Tables 2-4 before correction (pitch, yaw, roll), 5-7 after, in the same order.
  EXPECT_EQ(paper_goniometer_tables(1), (std::array<int, 2>{2, 5}));
  EXPECT_EQ(paper_goniometer_tables(2), (std::array<int, 2>{3, 6}));
  EXPECT_EQ(paper_goniometer_tables(0), (std::array<int, 2>{4, 7}));
}

TEST(PaperTables, GivenTheShippedSuiteThenEachGoniometerTitleNamesItsTables) {
  const SuiteDefinition def = load_suite_definition(default_suite_path());
  int seen = 0;
  for (const auto& e : def.experiments) {
    if (e.kind != Kind::kGoniometer) continue;
    const auto tn = paper_goniometer_tables(e.angle);
    const std::string want = "Tables " + std::to_string(tn[0]) + " and " + std::to_string(tn[1]);
    EXPECT_NE(e.title.find(want), std::string::npos) << e.title;
    ++seen;
  }
  EXPECT_EQ(seen, 3);
}

// Two rig moves per run whose after-estimates of the upper arm carry known offsets and
// overshoots, different per seed.
SuiteRun rig_run(size_t experiment, size_t point, int seed_index) {
  SuiteRun r;
  r.experiment = experiment;
  r.point = point;
  r.seed_index = seed_index;
  r.result.rig_axis = static_cast<int>(point);
  for (int k = 0; k < 2; ++k) {
    RigMove mv;
    mv.from_rad = k ? 30 * kDeg : 0.0;
    mv.to_rad = k ? 0.0 : 30 * kDeg;
    StepResponse& s = mv.est[0][kAfter];
    s.overshoot_rad = (0.1 + 0.1 * k + 0.02 * seed_index) * kDeg;  // 0.1 | 0.2 (+ seed)
    s.offset_rad = (k ? -0.3 - 0.1 * seed_index : 0.2) * kDeg;     // 0.2 | -0.3 (- seed)
    mv.est[0][kBefore].overshoot_rad = s.overshoot_rad;            // before = after
    r.result.rig_moves.push_back(mv);
  }
  return r;
}

TEST(RigTable, GivenKnownMovesThenOvershootAndOffsetCellsAreTheirMeansOverSeeds) {
  // GIVEN the shipped rig experiment with two seeds per point
  const SuiteDefinition def = load_suite_definition(default_suite_path());
  const size_t ei = experiment_index(def, "rig");
  std::vector<SuiteRun> runs;
  for (size_t p = 0; p < def.experiments[ei].points.size(); ++p)
    for (int s = 0; s < 2; ++s) runs.push_back(rig_run(ei, p, s));
  // WHEN tabled
  std::vector<std::string> notes;
  const ExperimentTables et = make_tables(def, ei, runs, notes);
  ASSERT_FALSE(et.tables.empty());
  const Table& t = et.tables[0];
  const auto& ua = t.rows[0];  // the first point, upper arm
  // THEN per seed: worst overshoot 0.2 + 0.02 s, mean (0.3 + 0.04 s) / 2, mean |offset|
  // (0.5 + 0.1 s) / 2, worst offset -(0.3 + 0.1 s); over seeds 0 and 1 their means
  EXPECT_NEAR(ua[column(t, "overshoot after (worst)")].mean, 0.21, 1e-9);
  EXPECT_NEAR(ua[column(t, "overshoot after (mean)")].mean, 0.16, 1e-9);
  EXPECT_NEAR(ua[column(t, "offset after (mean)")].mean, 0.275, 1e-9);
  EXPECT_NEAR(ua[column(t, "offset after (worst)")].mean, -0.35, 1e-9);
  EXPECT_NEAR(ua[column(t, "offset after (worst)")].std, 0.1 / std::sqrt(2.0), 1e-9);
  // and the paper's claim checked per row: after equals before here, so never "lower after"
  int lower_after = 0;
  for (const auto& c : t.comparisons)
    if (c.claim == Claim::kLowerAfter && c.quantity == "worst overshoot") {
      ++lower_after;
      if (c.node == 0) {
        EXPECT_DOUBLE_EQ(c.ours_mean, c.other_mean);
      }
    }
  EXPECT_EQ(lower_after, 6);                       // 3 axes x 2 nodes
  EXPECT_GE(gap_notes(t.comparisons).size(), 3u);  // the upper arm's rows at least
}

}  // namespace
}  // namespace armtwin::experiments::suite
