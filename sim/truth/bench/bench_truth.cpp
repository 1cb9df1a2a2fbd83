// Truth for both nodes over 60 s of simulated time, against a bare mj_step loop over the same
// compiled model in the same run. Counters: truth_s, bare_s (this thread's CPU seconds, so that
// other processes on a shared machine do not skew the ratio), ratio = truth_s / bare_s (target
// <= 1.25), wall_ratio (the same from wall-clock time) and csv_s (truth plus writing the CSV, CPU).
// Run: build/sim/truth/bench/bench_truth
#include "sim/truth/truth_generator.hpp"
#include "sim/truth/truth_io.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <numbers>

namespace {

using namespace armtwin;
using Clock = std::chrono::steady_clock;

sim::TruthConfig config(bool rig) {
  sim::TruthConfig c;
  c.arm_urdf_path = std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf";
  c.duration_s = 60.0;
  if (rig) {
    c.scene = sim::SceneKind::kRig;
    sim::RigSwing s;
    s.cycles = 100;  // longer than 60 s: the stepper moves all the time
    c.motion = s;
  } else {
    sim::SmoothRandom s;
    s.duration_s = 60.0;
    c.motion = s;
  }
  return c;
}

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
double wall_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void run_truth(benchmark::State& state, bool rig) {
  double truth_s = 0, bare_s = 0, csv_s = 0, truth_wall = 0, bare_wall = 0;
  const std::string csv =
      (std::filesystem::temp_directory_path() / "armtwin_bench_truth.csv").string();
  for (auto _ : state) {
    // Best of three for each figure: the machine is shared.
    truth_s = bare_s = csv_s = truth_wall = bare_wall = 1e9;
    for (int rep = 0; rep < 3; ++rep) {
      sim::TruthGenerator g(config(rig));
      sim::TruthSample s;
      auto t0 = Clock::now();
      double c0 = cpu_now();
      int64_t n = 0;
      while (g.next(s)) ++n;
      truth_s = std::min(truth_s, cpu_now() - c0);
      truth_wall = std::min(truth_wall, wall_since(t0));
      benchmark::DoNotOptimize(s);

      // The same compiled model, stepped bare for the same number of physics steps, in motion
      // (MuJoCo skips work for bodies at rest): the arm falls freely, the rig's motor applies a
      // small constant torque.
      const mjModel* m = g.model();
      mjData* d = mj_makeData(m);
      if (rig) d->ctrl[0] = 1e-3;
      const int64_t steps = n * g.substeps_per_sample();
      t0 = Clock::now();
      c0 = cpu_now();
      for (int64_t i = 0; i < steps; ++i) mj_step(m, d);
      bare_s = std::min(bare_s, cpu_now() - c0);
      bare_wall = std::min(bare_wall, wall_since(t0));
      benchmark::DoNotOptimize(d->qpos[0]);
      mj_deleteData(d);
    }
    sim::TruthGenerator g2(config(rig));
    sim::TruthSample s;
    const double c0 = cpu_now();
    sim::TruthCsvWriter w(csv, g2.joint_names());
    while (g2.next(s)) w.write(s);
    w.commit();
    csv_s = cpu_now() - c0;
  }
  std::filesystem::remove(csv);
  state.counters["truth_s"] = truth_s;
  state.counters["bare_s"] = bare_s;
  state.counters["ratio"] = truth_s / bare_s;
  state.counters["wall_ratio"] = truth_wall / bare_wall;
  state.counters["csv_s"] = csv_s;
}

void BM_Truth60sArm(benchmark::State& state) {
  run_truth(state, false);
}
void BM_Truth60sRig(benchmark::State& state) {
  run_truth(state, true);
}
BENCHMARK(BM_Truth60sArm)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Truth60sRig)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
