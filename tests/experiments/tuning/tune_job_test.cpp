// The whole tuning job on a short recorded scenario: shards merged give exactly the unsharded
// files, a rerun resumes from the journal, and best.toml is a [fusion] table the runner reads.
#include "experiments/tuning/tuner.hpp"
#include "tests/support/test_files.hpp"
#include "tests/support/thrown.hpp"
#include "tuning_test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace armtwin::experiments::tuning {
namespace {

using ::armtwin::test::read_test_file;

// One directory per test: ctest runs the tests of this file in parallel processes.
std::string dir() {
  return ::armtwin::test::test_dir("tune_job_test").string();
}

std::string write(const std::string& name, const std::string& text) {
  return ::armtwin::test::write_test_file("tune_job_test", name, text);
}

// No plots, no output; streams cached in the test's streams/.
TuneOptions quiet_options() {
  TuneOptions o;
  o.plot = false;
  o.quiet = true;
  o.stream_dir = dir() + "/streams";
  return o;
}

TuneDefinition definition() {
  const std::string sc = write("bend.toml", testing::kBendScenario);
  const std::string def = write("def.toml", R"(
[tune]
name = "bend"
seed = 3
sensitivity_points = 5
[objective]
method = "after"
total_rms = 1.0
worst = 0.2
[search]
grid = 3
max_evals = 24
[[param]]
key = "kp"
min = 0.05
max = 10.0
log = true
[[param]]
key = "ekf_r0.pitch"
min = 1e-6
max = 1e-1
log = true
[[train]]
scenario = ")" + sc + R"("
seeds = [4, 5]
[[held_out]]
scenario = ")" + sc + R"("
seeds = [6]
)");
  return load_tune_definition(def);
}

TEST(TuneJob, GivenTwoShardsWhenMergedThenBestTraceAndScoresEqualTheUnshardedRun) {
  std::filesystem::remove_all(dir());
  const TuneDefinition def = definition();
  ASSERT_EQ(def.train.size(), 2u);
  TuneOptions o = quiet_options();
  o.out_dir = dir() + "/whole";
  const TuneResult whole = run_tune(def, o);
  for (int i = 0; i < 2; ++i) {
    TuneDefinition d = def;
    d.search.shard_index = i;
    d.search.shard_count = 2;
    TuneOptions so = o;
    so.out_dir = dir() + "/shard" + std::to_string(i);
    EXPECT_FALSE(run_tune(d, so).result.complete);
  }
  TuneOptions mo = o;
  mo.out_dir = dir() + "/merged";
  mo.merge_dirs = {dir() + "/shard0", dir() + "/shard1"};
  const TuneResult merged = run_tune(def, mo);
  EXPECT_EQ(merged.result.evaluated, whole.result.evaluated - 9);  // the 3 x 3 grid came merged
  for (const char* f : {"best.toml", "trace.csv", "scores.csv", "sensitivity.csv", "journal.tsv"})
    EXPECT_EQ(read_test_file(dir() + "/merged/" + f), read_test_file(dir() + "/whole/" + f)) << f;

  // A rerun replays the journal: nothing new is evaluated, the same best comes out.
  const TuneResult again = run_tune(def, o);
  EXPECT_EQ(again.result.evaluated, 0);
  EXPECT_EQ(again.best_values, whole.best_values);

  // best.toml is a [fusion] table: applied to a run it sets the tuned values (float-rounded).
  RunConfig rc;
  apply_fusion_file(dir() + "/whole/best.toml", rc);
  for (int n = 0; n < 2; ++n) {
    EXPECT_FLOAT_EQ(rc.system.node[n].firmware.fusion.mahony.kp,
                    static_cast<float>(whole.best_values[0]));
    EXPECT_FLOAT_EQ(rc.system.node[n].firmware.fusion.ekf.r0_rad2[1],
                    static_cast<float>(whole.best_values[1]));
  }
}

TEST(TuneJob, GivenOnlyEkfParamsTunedWhenRunWithTheMahonyCacheThenOutputsEqualTheUncachedRun) {
  std::filesystem::remove_all(dir());
  // GIVEN the definition above without kp (only EKF keys: the Mahony cache applies)
  TuneDefinition def = definition();
  def.params.erase(def.params.begin());
  def.search.start_u.erase(def.search.start_u.begin());
  def.params.push_back({"r_accel_gain", 1.0, 1000.0, true});
  def.search.start_u.push_back(0.5);
  ASSERT_TRUE(tunes_only_ekf(def));
  ASSERT_FALSE(tunes_only_ekf(definition()));
  TuneOptions o = quiet_options();
  // WHEN tuned with the cache and without it
  o.out_dir = dir() + "/cached";
  const TuneResult cached = run_tune(def, o);
  o.out_dir = dir() + "/full";
  o.cache_mahony = false;
  const TuneResult full = run_tune(def, o);
  // THEN every output file is byte-identical (each evaluation gave the same bits)
  EXPECT_GT(cached.result.evaluated, 9);
  EXPECT_EQ(cached.result.evaluated, full.result.evaluated);
  for (const char* f : {"best.toml", "trace.csv", "scores.csv", "sensitivity.csv", "journal.tsv"})
    EXPECT_EQ(read_test_file(dir() + "/cached/" + f), read_test_file(dir() + "/full/" + f)) << f;
}

TEST(TuneJob, GivenABadDefinitionWhenLoadedThenTheErrorNamesFileLineAndKey) {
  const std::string p = write("bad.toml",
                              "[[param]]\nkey = \"kq\"\nmin = 0\nmax = 1\n"
                              "[[train]]\nscenario = \"x.toml\"\n");
  const ScenarioError e = ::armtwin::test::config_error_of([&] { (void)load_tune_definition(p); });
  EXPECT_EQ(e.file(), p);
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.key(), "param[0].key");
}

}  // namespace
}  // namespace armtwin::experiments::tuning
