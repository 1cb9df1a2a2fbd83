// What the filters of fusion/ have in common around their own arithmetic, written once: the
// three structs a filter is made of (its own Params, State and Coefficients) with their
// accessors, and the finite guard around a step (finite_guard.hpp). Both are bases the filter
// names itself in (CRTP): no virtual call, no storage beyond the filter's own, and the filter's
// step inlines into update() on the host and the Cortex-M4F alike.
#pragma once

#include "fusion/finite_guard.hpp"
#include "fusion/scalar.hpp"

namespace armtwin::fusion {

// A filter's Params (what is tuned), State (what evolves) and Coefficients (derived from Params
// and the nominal period by the filter's setup()). reset() returns the State to its default; a
// filter whose start state depends on its coefficients declares its own.
template <typename P, typename S, typename C>
class FilterParts {
 public:
  using Params = P;
  using State = S;
  using Coefficients = C;

  void reset() { state_ = State{}; }
  const State& getState() const { return state_; }
  void setState(const State& s) { state_ = s; }
  const Params& params() const { return params_; }
  const Coefficients& coefficients() const { return coeffs_; }
  // The nominal sample period given to setup() [s].
  auto nominalDt_s() const { return coeffs_.dt_s; }

 protected:
  Params params_{};
  Coefficients coeffs_{};
  State state_{};
};

// update() as the filter's updateUnguarded() followed by the guard: a non-finite probe of the
// step's gyro sample and dt and of the result restarts the filter (Derived::reset()) and is
// counted in guardCounters(), so no NaN or infinity leaves it. The gyro and dt are probed as
// inputs because they reach the attitude only through normalized(), which maps a NaN attitude
// to the identity. Derived provides updateUnguarded(omega_S, f_S, m_S, dt_s, m_fresh),
// probeWith(inputs) (the inputs' probe plus its state's), reset() and nominalDt_s().
template <typename Derived, typename T>
class FiniteGuard {
 public:
  // omega_S [rad/s], f_S [m/s^2], m_S [uT], dt_s [s]; m_fresh: m_S is a new sample.
  void update(const Vec3<T>& omega_S, const Vec3<T>& f_S, const Vec3<T>& m_S, T dt_s,
              bool m_fresh = true) {
    Derived& d = static_cast<Derived&>(*this);
    d.updateUnguarded(omega_S, f_S, m_S, dt_s, m_fresh);
    if (!probeFinite(d.probeWith(finiteProbe(omega_S) + dt_s * T(0)))) {
      d.reset();
      ++guard_.state_resets;
    }
  }

  // Same with the nominal period given to setup().
  void update(const Vec3<T>& omega_S, const Vec3<T>& f_S, const Vec3<T>& m_S) {
    update(omega_S, f_S, m_S, static_cast<const Derived&>(*this).nominalDt_s(), true);
  }

  const FiniteGuardCounters& guardCounters() const { return guard_; }

 private:
  FiniteGuardCounters guard_{};
};

}  // namespace armtwin::fusion
