// One node's oscillator on the host: the node's own time (what micros() reads, what its 1 kHz
// loop counts) against true time. The frequency error epsilon [ppm] makes node time run fast
// (epsilon > 0) or slow:
//   d t_node / d t_true = 1 + epsilon(t_true) * 1e-6,
//   epsilon(t) = epsilon_0 + drift_ppm_per_s * t + random walk (sigma_rw ppm/sqrt(s)).
// So after N node ticks of 1 ms, t_true has moved on N * 1 ms / (1 + epsilon * 1e-6), and after
// a true time t the node reads t * (1 + epsilon * 1e-6) more. epsilon is held over each step the
// clock takes (one node tick, or one start-up delay) and updated at its end (Euler).
// Typical figures: an STM32's HSE crystal +-10..50 ppm at 25 degC, a few ppm more over
// temperature; the internal HSI RC oscillator +-1 % (10,000 ppm).
#pragma once

#include <cmath>
#include <cstdint>

#include "sim/sensors/random.hpp"

namespace armtwin::firmware::host {

struct NodeClockParams {
  double frequency_error_ppm = 0.0;         // epsilon_0, fixed part [ppm]
  double frequency_error_std_ppm = 0.0;     // drawn per seed, N(0, std), added to the fixed part
  double drift_ppm_per_s = 0.0;             // linear change of epsilon with true time [ppm/s]
  double random_walk_ppm_per_sqrt_s = 0.0;  // random walk of epsilon [ppm/sqrt(s)]
  int64_t offset_ns = 0;                    // node time minus true time at power-up [ns]

  bool ideal() const {
    return frequency_error_ppm == 0.0 && frequency_error_std_ppm == 0.0 && drift_ppm_per_s == 0.0 &&
           random_walk_ppm_per_sqrt_s == 0.0;
  }
};

struct NodeClockState {
  double t_true_ns = 0.0;  // true time of the node's present instant [ns]
  int64_t t_node_ns = 0;   // the node's own time at that instant [ns]
  double error_ppm = 0.0;  // epsilon now [ppm]
};

// Stream ids of derive_seed(node_seed, kClockStreamId, term); never renumber.
inline constexpr uint64_t kClockStreamId = 0xC10C;
enum class ClockTerm : uint64_t { kInitialError = 1, kRandomWalk = 2 };

class NodeClock {
 public:
  // `seed` is the node's seed (sensors::node_seed(scenario_seed, node)).
  NodeClock(const NodeClockParams& p, uint64_t seed)
      : p_(p),
        rw_(sim::sensors::derive_seed(seed, kClockStreamId,
                                      static_cast<uint64_t>(ClockTerm::kRandomWalk))) {
    initial_ppm_ = p.frequency_error_ppm;
    if (p.frequency_error_std_ppm != 0.0) {
      sim::sensors::Rng r(sim::sensors::derive_seed(
          seed, kClockStreamId, static_cast<uint64_t>(ClockTerm::kInitialError)));
      initial_ppm_ += p.frequency_error_std_ppm * r.normal();
    }
    s_.error_ppm = initial_ppm_;
  }

  // Power-up at true time t_true_ns: node time starts at t_true_ns + offset_ns.
  void start(int64_t t_true_ns) {
    s_.t_true_ns = static_cast<double>(t_true_ns);
    s_.t_node_ns = t_true_ns + p_.offset_ns;
    s_.error_ppm = initial_ppm_;
  }

  // A reset at true time t_true_ns: the node's time counts from its power-on again (micros()
  // starts over), from offset_ns; the oscillator's frequency error carries on.
  void restart(double t_true_ns) {
    s_.t_true_ns = t_true_ns;
    s_.t_node_ns = p_.offset_ns;
  }

  // Node time moves on by dt_node_ns (>= 0); true time follows at the present rate.
  void advance_node(int64_t dt_node_ns) {
    const double dt_true = static_cast<double>(dt_node_ns) / rate();
    s_.t_true_ns += dt_true;
    s_.t_node_ns += dt_node_ns;
    if (p_.drift_ppm_per_s != 0.0) s_.error_ppm += p_.drift_ppm_per_s * dt_true * 1e-9;
    if (p_.random_walk_ppm_per_sqrt_s != 0.0)
      s_.error_ppm += p_.random_walk_ppm_per_sqrt_s * std::sqrt(dt_true * 1e-9) * rw_.normal();
  }

  // The true time at which the node reads t_node_ns (at the present rate, t_node_ns >= now).
  double true_at_node(int64_t t_node_ns) const {
    return s_.t_true_ns + static_cast<double>(t_node_ns - s_.t_node_ns) / rate();
  }
  // What the node reads at true time t_true_ns (at the present rate, near now) [ns].
  double node_at_true(double t_true_ns) const {
    return static_cast<double>(s_.t_node_ns) + (t_true_ns - s_.t_true_ns) * rate();
  }

  const NodeClockParams& params() const { return p_; }
  const NodeClockState& state() const { return s_; }
  double initial_error_ppm() const { return initial_ppm_; }  // epsilon_0 with this seed's draw

 private:
  double rate() const { return 1.0 + s_.error_ppm * 1e-6; }

  NodeClockParams p_;
  NodeClockState s_;
  double initial_ppm_ = 0.0;
  sim::sensors::Rng rw_;
};

}  // namespace armtwin::firmware::host
