// Seeded random streams for the sensor models: one small generator per error term, own normal
// draws.
//
// Why not std::mt19937_64 + std::normal_distribution: the distribution's algorithm is
// implementation-defined (output differs between libstdc++ and libc++), and mt19937_64 carries 2.5
// kB of state per stream; with ~10 streams per chip that thrashes the cache. xoshiro256** has 32
// bytes of state and its output is fully specified, so draws are byte-identical on every platform
// whose libm log() and sqrt() agree (sqrt is exact by IEEE 754; glibc's log is correctly rounded in
// practice).
#pragma once

#include <cmath>
#include <cstdint>

namespace armtwin::sim::sensors {

// splitmix64 step (Steele, Lea, Flood 2014): advances x and returns a well-mixed 64-bit value.
inline uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Sub-seed for stream (a, b) of `seed`: chained splitmix64 so nearby inputs give unrelated seeds.
inline uint64_t derive_seed(uint64_t seed, uint64_t a, uint64_t b) {
  uint64_t x = seed;
  uint64_t h = splitmix64(x);
  x = h ^ a;
  h = splitmix64(x);
  x = h ^ b;
  return splitmix64(x);
}

// The seed of one node's sensors from the scenario seed. Pass this to the models / virtual chips;
// each error term then derives its own stream as derive_seed(node_seed, chip, term).
inline uint64_t node_seed(uint64_t scenario_seed, int node) {
  return derive_seed(scenario_seed, 0x4E4F4445ULL /* "NODE" */, static_cast<uint64_t>(node));
}

// xoshiro256** (Blackman & Vigna 2018), state filled from splitmix64 of the seed.
class Rng {
 public:
  Rng() : Rng(0) {}
  explicit Rng(uint64_t seed) { reseed(seed); }

  void reseed(uint64_t seed) {
    uint64_t x = seed;
    for (auto& w : s_) w = splitmix64(x);
    has_spare_ = false;
    spare_ = 0.0;
  }

  uint64_t next_u64() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform on [0, 1) with 53 random bits (exact, no rounding).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Uniform on (0, 1): never 0, so its log is finite.
  double uniform_open() { return (static_cast<double>(next_u64() >> 11) + 0.5) * 0x1.0p-53; }

  // Standard normal by the ziggurat method (Marsaglia & Tsang 2000, 128 layers) on 64-bit draws:
  // 7 low bits pick the layer, the top 56 bits are the signed abscissa. ~99 % of draws take the
  // fast path (one multiply, one compare, no libm call); the wedges and the tail use exp()/log().
  double normal();

  // Standard normal by Marsaglia's polar method, kept as an independent reference for tests; the
  // second value of each pair is kept for the next call (part of the stream's state).
  double normal_polar() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double k = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * k;
    has_spare_ = true;
    return u * k;
  }

  bool operator==(const Rng&) const = default;

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4] = {0, 0, 0, 0};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

namespace detail {
struct ZigguratTables {
  uint64_t k[128];  // acceptance bounds of |hz| per layer
  double w[128];    // abscissa per unit of hz per layer
  double f[128];    // exp(-x_i^2 / 2) at each layer edge
};
inline constexpr double kZigR = 3.442619855899;  // start of the tail
inline const ZigguratTables& ziggurat_tables() {
  static const ZigguratTables t = [] {
    ZigguratTables z{};
    constexpr double m = 0x1.0p55;             // |hz| < 2^55
    constexpr double v = 9.91256303526217e-3;  // area of each layer
    double dn = kZigR, tn = dn;
    const double q = v / std::exp(-0.5 * dn * dn);
    z.k[0] = static_cast<uint64_t>(dn / q * m);
    z.k[1] = 0;
    z.w[0] = q / m;
    z.w[127] = dn / m;
    z.f[0] = 1.0;
    z.f[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(v / dn + std::exp(-0.5 * dn * dn)));
      z.k[i + 1] = static_cast<uint64_t>(dn / tn * m);
      tn = dn;
      z.f[i] = std::exp(-0.5 * dn * dn);
      z.w[i] = dn / m;
    }
    return z;
  }();
  return t;
}
}  // namespace detail

inline double Rng::normal() {
  const detail::ZigguratTables& z = detail::ziggurat_tables();
  for (;;) {
    const uint64_t u = next_u64();
    const int i = static_cast<int>(u & 127);
    const int64_t hz = static_cast<int64_t>(u) >> 8;  // arithmetic shift (C++20): [-2^55, 2^55)
    const uint64_t ahz = hz < 0 ? static_cast<uint64_t>(-hz) : static_cast<uint64_t>(hz);
    const double x = static_cast<double>(hz) * z.w[i];
    if (ahz < z.k[i]) return x;
    if (i == 0) {  // the tail beyond R, by Marsaglia's exponential rejection
      double xt, y;
      do {
        xt = -std::log(uniform_open()) / detail::kZigR;
        y = -std::log(uniform_open());
      } while (y + y < xt * xt);
      return hz > 0 ? detail::kZigR + xt : -detail::kZigR - xt;
    }
    if (z.f[i] + uniform() * (z.f[i - 1] - z.f[i]) < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace armtwin::sim::sensors
