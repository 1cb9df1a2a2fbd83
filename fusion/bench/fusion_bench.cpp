// ns per node update on the host: Mahony alone and Mahony-EKF, float and double.
// Goal (issue 4): Mahony-EKF in float <= 200 ns. The inputs are a precomputed 1 kHz stream of a
// slowly turning, slightly accelerating node so every branch of a normal update runs.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "fusion/fusion.hpp"

namespace {

namespace af = armtwin::fusion;

template <typename T>
struct Stream {
  static constexpr int kN = 4096;
  std::array<af::Vec3<T>, kN> omega_S;
  std::array<af::Vec3<T>, kN> f_S;
  std::array<af::Vec3<T>, kN> m_S;
  Stream() {
    for (int k = 0; k < kN; ++k) {
      const double t = 0.001 * k;
      omega_S[k] = af::Vec3<T>(T(0.3 * std::sin(t)), T(0.2 * std::cos(0.7 * t)), T(0.1));
      f_S[k] = af::Vec3<T>(T(0.3 * std::sin(3.0 * t)), T(0.2), T(9.7 + 0.2 * std::cos(t)));
      m_S[k] = af::Vec3<T>(T(20.0 * std::cos(0.1 * t)), T(20.0 * std::sin(0.1 * t)), T(-37.0));
    }
  }
};

// What the node program reads after each update.
template <typename T>
af::Quat<T> output(const af::Mahony<T>& f) {
  return f.quat_WS();
}
template <typename T>
af::EulerAngles<T> output(const af::MahonyEkf<T>& f) {
  return f.eulerAfter();
}

template <typename Filter, typename T>
void runFilter(benchmark::State& st) {
  static const Stream<T> s;
  Filter filter(typename Filter::Params{}, T(0.001));
  int k = 0;
  for (auto _ : st) {
    filter.update(s.omega_S[k], s.f_S[k], s.m_S[k], T(0.001), (k % 10) == 0);
    benchmark::DoNotOptimize(output(filter));
    k = (k + 1) & (Stream<T>::kN - 1);
  }
}

void BM_MahonyFloat(benchmark::State& st) {
  runFilter<af::Mahony<float>, float>(st);
}
void BM_MahonyDouble(benchmark::State& st) {
  runFilter<af::Mahony<double>, double>(st);
}
void BM_MahonyEkfFloat(benchmark::State& st) {
  runFilter<af::MahonyEkf<float>, float>(st);
}
void BM_MahonyEkfDouble(benchmark::State& st) {
  runFilter<af::MahonyEkf<double>, double>(st);
}

BENCHMARK(BM_MahonyFloat);
BENCHMARK(BM_MahonyDouble);
BENCHMARK(BM_MahonyEkfFloat);
BENCHMARK(BM_MahonyEkfDouble);

}  // namespace

BENCHMARK_MAIN();
