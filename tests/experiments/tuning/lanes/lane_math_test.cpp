// The lane versions of the portable functions against the scalar ones, lane by lane, bit for bit:
// on dense grids, across the branch points of each function (the reduction ranges, tan(pi/12),
// |y| = |x|, the quadrants, +-pi) and on the special values (+-0, NaN, +-inf, beyond the range).
#include "fusion/portable_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#pragma GCC push_options
#pragma GCC target("avx2")
#include "experiments/tuning/lanes/lane_math.hpp"

namespace armtwin::experiments::tuning::lanes {
namespace {

namespace pm = fusion::pm;

template <typename S>
bool same_bits(S a, S b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Arguments: a grid over [-lim, lim], the branch points and their neighbours, special values.
template <typename S>
std::vector<S> arguments(double lim) {
  std::vector<S> v;
  for (int i = -20000; i <= 20000; ++i) v.push_back(static_cast<S>(lim * i / 20000.0));
  for (double c : {0.26794919243112270647, 0.5773502691896257, 1.0, 3.14159265358979,
                   1.5707963267948966, 0.7853981633974483, 1e4, 2.0 * 3.14159265358979}) {
    S x = static_cast<S>(c);
    for (int k = 0; k < 4; ++k) {
      v.push_back(x);
      v.push_back(-x);
      x = std::nextafter(x, S(10) * x);
    }
    x = static_cast<S>(c);
    for (int k = 0; k < 4; ++k) {
      x = std::nextafter(x, S(0));
      v.push_back(x);
      v.push_back(-x);
    }
  }
  for (S x : {S(0), -S(0), std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity(),
              -std::numeric_limits<S>::infinity(), S(2e4), S(-3e7), S(1e-30), S(-1e-30)})
    v.push_back(x);
  while (v.size() % kLanes) v.push_back(S(0.125));  // a multiple of both lane counts
  return v;
}

template <typename S>
typename Lanes<S>::V load(const std::vector<S>& v, size_t i) {
  typename Lanes<S>::V r;
  for (int k = 0; k < kCount<decltype(r)>; ++k) r[k] = v[i + static_cast<size_t>(k)];
  return r;
}

template <typename S>
void check_unary() {
  const std::vector<S> xs = arguments<S>(40.0);
  int mismatches = 0;
  constexpr int n = kCount<typename Lanes<S>::V>;
  for (size_t i = 0; i < xs.size(); i += n) {
    const auto x = load(xs, i);
    typename Lanes<S>::V s, c;
    sinCos<S>(x, s, c);
    const auto w = wrapPi<S>(x);
    const auto a = asin<S>(x * S(0.03));
    for (int k = 0; k < n; ++k) {
      const S xk = xs[i + static_cast<size_t>(k)];
      S ss, cc;
      pm::sinCos(xk, ss, cc);
      mismatches += !same_bits(s[k], ss) + !same_bits(c[k], cc) + !same_bits(w[k], pm::wrapPi(xk)) +
                    !same_bits(a[k], pm::asin(xk * S(0.03)));
      if (mismatches && mismatches < 5 && !same_bits(s[k], ss))
        ADD_FAILURE() << "sinCos(" << xk << "): " << s[k] << " vs " << ss;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

template <typename S>
void check_atan2() {
  // Pairs (y, x) over the plane, on the diagonals |y| = |x|, the axes and the special values.
  const std::vector<S> ys = arguments<S>(3.0);
  int mismatches = 0;
  constexpr int n = kCount<typename Lanes<S>::V>;
  for (S scale : {S(1), S(-1), S(0.5), S(1e-3), S(0)}) {
    for (size_t i = 0; i < ys.size(); i += n) {
      const auto y = load(ys, i);
      for (const auto& x :
           {y * scale, -y, y, typename Lanes<S>::V{} + S(1), typename Lanes<S>::V{} - S(0)}) {
        const auto r = atan2<S>(y, x);
        for (int k = 0; k < n; ++k) mismatches += !same_bits(r[k], pm::atan2(y[k], x[k]));
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(LaneMath, GivenFloatLanesWhenSinCosWrapPiAsinThenEachLaneHasTheScalarBits) {
  ASSERT_TRUE(__builtin_cpu_supports("avx2")) << "this CPU has no AVX2: the lanes cannot run";
  check_unary<float>();
}
TEST(LaneMath, GivenDoubleLanesWhenSinCosWrapPiAsinThenEachLaneHasTheScalarBits) {
  ASSERT_TRUE(__builtin_cpu_supports("avx2")) << "this CPU has no AVX2: the lanes cannot run";
  check_unary<double>();
}
TEST(LaneMath, GivenFloatLanesWhenAtan2ThenEachLaneHasTheScalarBits) {
  ASSERT_TRUE(__builtin_cpu_supports("avx2")) << "this CPU has no AVX2: the lanes cannot run";
  check_atan2<float>();
}
TEST(LaneMath, GivenDoubleLanesWhenAtan2ThenEachLaneHasTheScalarBits) {
  ASSERT_TRUE(__builtin_cpu_supports("avx2")) << "this CPU has no AVX2: the lanes cannot run";
  check_atan2<double>();
}
TEST(LaneMath, GivenLanesWhenSelectThenEachLaneTakesItsOwnSide) {
  // GIVEN lanes 0..7 and a mask true on the odd ones; WHEN selected THEN odd lanes take a
  F8 a{}, b{};
  for (int k = 0; k < kLanes; ++k) {
    a[k] = static_cast<float>(k);
    b[k] = -1.0f;
  }
  const I8 odd = (__builtin_convertvector(a, I8) & 1) == 1;
  const F8 r = sel(odd, a, b);
  for (int k = 0; k < kLanes; ++k) EXPECT_EQ(r[k], k % 2 ? static_cast<float>(k) : -1.0f);
  EXPECT_TRUE(any(odd));
  EXPECT_FALSE(all(odd));
}

}  // namespace
}  // namespace armtwin::experiments::tuning::lanes

#pragma GCC pop_options
