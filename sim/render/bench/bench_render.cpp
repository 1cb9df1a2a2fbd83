// Frames per second of the arm view on OSMesa's software rasteriser (goal: >= 25 fps at
// 640x480 with the default options). Run from the repository root: build-*/sim/render/bench/
// bench_render. The "fps" counter is frames per wall-clock second of render() (scene update,
// rasterisation and read-back, no file output).
#include "sim/render/arm_view.hpp"
#include "sim/render/video_writer.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

using namespace armtwin;

const models::ArmModel& arm() {
  static const models::ArmModel a = models::load_arm_urdf("models/arm.urdf");
  return a;
}

// A moving pose with a ghost 20 deg off, as in a real sequence.
void draw_frames(benchmark::State& st, sim::render::ArmView& view) {
  sim::TruthSample s;
  s.joint_count = 5;
  sim::render::Image img;
  const Eigen::Quaterniond off(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()));
  int64_t k = 0;
  for (auto _ : st) {
    s.k = k;
    s.t_ns = k * 40000000;
    s.q_joint = {0.4 + 0.3 * std::sin(0.1 * k), 0.3, 0.2, 0.8 + 0.5 * std::sin(0.07 * k), 0.5};
    const auto p = view.true_pose(s);
    const sim::render::EstimateQ est{off * Eigen::Quaterniond(p.X_WU.linear()),
                                     off * Eigen::Quaterniond(p.X_WF.linear())};
    view.render(s, &est, sim::render::Camera::arm_default(), img);
    benchmark::DoNotOptimize(img.rgb.data());
    ++k;
  }
  st.counters["fps"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

// Args: width, height, multisamples, skybox, shadows, reflections.
void BM_ArmView(benchmark::State& st) {
  sim::render::RenderOptions o;
  o.multisamples = static_cast<int>(st.range(2));
  o.skybox = st.range(3) != 0;
  o.shadows = st.range(4) != 0;
  o.reflections = st.range(5) != 0;
  sim::render::ArmView view(arm(), models::SceneOptions{}, static_cast<int>(st.range(0)),
                            static_cast<int>(st.range(1)), o);
  draw_frames(st, view);
}
BENCHMARK(BM_ArmView)
    ->ArgNames({"w", "h", "msaa", "sky", "shadow", "refl"})
    ->Args({640, 480, 0, 0, 0, 0})  // default
    ->Args({640, 480, 4, 0, 0, 0})
    ->Args({640, 480, 2, 0, 0, 0})
    ->Args({640, 480, 0, 1, 0, 0})
    ->Args({640, 480, 0, 0, 1, 1})
    ->Args({320, 240, 0, 0, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

// Default render plus the PNG write of a frame sequence.
void BM_ArmViewPng(benchmark::State& st) {
  sim::render::ArmView view(arm(), models::SceneOptions{}, 640, 480);
  const auto dir = std::filesystem::temp_directory_path() / "armtwin_bench_render";
  std::filesystem::create_directories(dir);
  sim::TruthSample s;
  s.joint_count = 5;
  s.q_joint[3] = 1.0;
  sim::render::Image img;
  for (auto _ : st) {
    view.render(s, nullptr, sim::render::Camera::arm_default(), img);
    sim::render::write_png((dir / "bench.png").string(), img);
  }
  std::filesystem::remove_all(dir);
  st.counters["fps"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ArmViewPng)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
