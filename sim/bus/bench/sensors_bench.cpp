// Sensor synthesis cost per 1 ms truth tick for both nodes (ICM-20602 + AK8975 each, all error
// terms on, the paper's configuration: +-2000 dps, +-8 g, DLPF_CFG 1, 1 kHz; the magnetometer in
// single-measurement mode restarted every 10 ms with a moving dipole). Target: well under 1 us per
// tick, i.e. under 10 % of truth generation (~4 MuJoCo steps of ~2.3 us).
#include "sim/bus/virtual_ak8975.hpp"
#include "sim/bus/virtual_icm20602.hpp"
#include "sim/sensors/ak8975.hpp"
#include "sim/sensors/icm20602.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using namespace armtwin::sim;
using namespace armtwin::sim::sensors;

NodeTruth truth_at(int64_t k, int node) {
  NodeTruth t;
  const double s = static_cast<double>(k) * 1e-3;
  t.omega_S = {0.3 * std::sin(s + node), 0.2, -0.1};
  t.f_S = {0.1, 0.2 * std::cos(s), 9.8};
  t.m_S = {-2.58, 33.95, -37.01};
  t.p_WS_W = {0.3 + 0.1 * node, 0.0, 0.0};
  return t;
}

Ak8975Params mag_params() {
  Ak8975Params p;
  MagneticDipole d;
  d.keys.push_back({0.0, Eigen::Vector3d(1.0, 0.5, 0.0), Eigen::Vector3d(0, 0, 0.5)});
  d.keys.push_back({1e6, Eigen::Vector3d(0.5, 0.5, 0.0), Eigen::Vector3d(0, 0, 0.5)});
  p.dipoles.push_back(d);
  return p;
}

// Models only: what the truth-to-readings pipeline costs.
void BM_ModelsBothNodesPerTick(benchmark::State& state) {
  Icm20602Params ip;
  Ak8975Params ap = mag_params();
  Icm20602Model imu0(ip, node_seed(1, 0)), imu1(ip, node_seed(1, 1));
  Ak8975Model mag0(ap, node_seed(1, 0)), mag1(ap, node_seed(1, 1));
  NodeTruth t0 = truth_at(0, 0), t1 = truth_at(0, 1);
  int64_t k = 0;
  for (auto _ : state) {
    const int64_t t_ns = k * 1'000'000;
    t0.omega_S[0] = 0.3 * std::sin(1e-3 * static_cast<double>(k));  // cheap changing input
    t1.omega_S[0] = -t0.omega_S[0];
    imu0.advance(t0, t_ns);
    imu1.advance(t1, t_ns);
    if (k % 10 == 0) {
      benchmark::DoNotOptimize(mag0.measure(t0, t_ns));
      benchmark::DoNotOptimize(mag1.measure(t1, t_ns));
    }
    benchmark::DoNotOptimize(imu0.latest());
    benchmark::DoNotOptimize(imu1.latest());
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ModelsBothNodesPerTick);

// Register-level chips including the driver's traffic: a 14-byte SPI burst per tick per node and a
// magnetometer read (8 bytes) + restart every 10 ms.
void BM_VirtualChipsBothNodesPerTick(benchmark::State& state) {
  Icm20602Params ip;
  Ak8975Params ap = mag_params();
  armtwin::sim::bus::VirtualIcm20602 imu[2] = {{ip, node_seed(1, 0)}, {ip, node_seed(1, 1)}};
  armtwin::sim::bus::VirtualAk8975 mag[2] = {{ap, node_seed(1, 0)}, {ap, node_seed(1, 1)}};
  auto wr = [](armtwin::sim::bus::SpiDevice& d, uint8_t reg, uint8_t v) {
    d.select();
    d.transfer(reg);
    d.transfer(v);
    d.deselect();
  };
  for (auto& d : imu) {
    wr(d, 0x6B, 0x01);
    wr(d, 0x1A, 0x01);
    wr(d, 0x1B, 0x18);
    wr(d, 0x1C, 0x10);
    wr(d, 0x1D, 0x01);
  }
  NodeTruth t[2] = {truth_at(0, 0), truth_at(0, 1)};
  int64_t k = 0;
  uint8_t buf[14];
  for (auto _ : state) {
    const int64_t t_ns = k * 1'000'000;
    for (int n = 0; n < 2; ++n) {
      t[n].omega_S[0] = 0.3 * std::sin(1e-3 * static_cast<double>(k + n));
      imu[n].advance(t[n], t_ns);
      mag[n].advance(t[n], t_ns);
      imu[n].select();
      imu[n].transfer(0x3B | 0x80);
      for (auto& b : buf) b = imu[n].transfer(0);
      imu[n].deselect();
      if (k % 10 == 0) {
        const uint8_t st1 = 0x02;
        mag[n].write(&st1, 1);
        mag[n].read(buf, 8);
        const uint8_t cntl[2] = {0x0A, 0x01};
        mag[n].write(cntl, 2);
      }
    }
    benchmark::DoNotOptimize(buf);
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VirtualChipsBothNodesPerTick);

}  // namespace

BENCHMARK_MAIN();
