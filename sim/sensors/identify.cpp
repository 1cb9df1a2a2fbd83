#include "sim/sensors/identify.hpp"

#include "sim/io/text_io.hpp"
#include "sim/io/toml_reader.hpp"
#include "sim/sensors/kalibr_yaml.hpp"
#include "sim/sensors/param_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace armtwin::sim::sensors {
namespace {

constexpr double kFlickerFloor = 0.664;  // flicker Allan floor = sqrt(2 ln 2 / pi) B
// A term dominates at a tau when it holds at least this share of the model variance there.
constexpr double kResolvedShare = 0.5;
// ... at a tau measured with at least this many degrees of freedom (adev known to about 15 %):
// the last points of a short record scatter by a factor of two and would "resolve" anything.
constexpr double kResolvedDof = 20.0;
// The Gauss-Markov peak (1.89 tau_c) must lie this far above the shortest fitted tau, so that a
// bump does not stand in for the filter's roll-off at the first few clusters.
constexpr double kGmPeakAboveShortest = 3.0;

const Eigen::Vector3d kMinusG_W{0.0, 0.0, kStandardGravity};  // -g_W in ENU [m/s^2]

struct FitPoint {
  double tau, avar, weight;  // weight: the point's degrees of freedom (var of log AVAR ~ 2 / dof)
};

// Non-negative least squares of sum_i w_i (x . phi_i - y_i)^2 / ref_i^2 over the enabled columns,
// by solving every subset of columns and keeping the best feasible one (exact for three columns).
struct Nnls {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  double cost = std::numeric_limits<double>::infinity();
};
Nnls nnls3(const std::vector<Eigen::Vector3d>& phi, const std::vector<double>& y,
           const std::vector<double>& w, const std::array<bool, 3>& allowed) {
  Nnls best;
  for (int mask = 1; mask < 8; ++mask) {
    bool ok = true;
    for (int j = 0; j < 3; ++j)
      if ((mask >> j & 1) && !allowed[j]) ok = false;
    if (!ok) continue;
    std::vector<int> cols;
    for (int j = 0; j < 3; ++j)
      if (mask >> j & 1) cols.push_back(j);
    const int k = static_cast<int>(cols.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(k, k);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(k);
    for (size_t i = 0; i < y.size(); ++i)
      for (int r = 0; r < k; ++r) {
        b[r] += w[i] * phi[i][cols[r]] * y[i];
        for (int c = 0; c < k; ++c) A(r, c) += w[i] * phi[i][cols[r]] * phi[i][cols[c]];
      }
    const Eigen::VectorXd s = A.ldlt().solve(b);
    if (!s.allFinite() || (s.array() < 0.0).any()) continue;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int r = 0; r < k; ++r) x[cols[r]] = s[r];
    double cost = 0.0;
    for (size_t i = 0; i < y.size(); ++i) {
      const double e = x.dot(phi[i]) - y[i];
      cost += w[i] * e * e;
    }
    if (cost < best.cost) best = {x, cost};
  }
  return best;
}

struct Coeffs {  // AVAR = a / tau + c g(tau; tau_c) + k tau / 3
  double a = 0.0, c = 0.0, k = 0.0, tau_c = 0.0;
  double cost = std::numeric_limits<double>::infinity();
};

Eigen::Vector3d basis(double tau, double tau_c) {
  return {1.0 / tau, tau_c > 0.0 ? gauss_markov_avar(tau, tau_c) : 0.0, tau / 3.0};
}

// Fit at one tau_c: least squares of log(model / measured), by Gauss-Newton steps that each solve
// a relative-error problem with the previous model as the reference (the first with the
// measurement).
Coeffs fit_at(const std::vector<FitPoint>& pts, double tau_c, const std::array<bool, 3>& allowed) {
  std::vector<Eigen::Vector3d> phi;
  std::vector<double> y, ref, w(pts.size());
  for (const auto& p : pts) {
    phi.push_back(basis(p.tau, tau_c));
    y.push_back(p.avar);
    ref.push_back(p.avar);
  }
  Coeffs best;
  best.tau_c = tau_c;
  for (int iter = 0; iter < 6; ++iter) {
    for (size_t i = 0; i < pts.size(); ++i) w[i] = pts[i].weight / (ref[i] * ref[i]);
    const Nnls s = nnls3(phi, y, w, allowed);
    if (!std::isfinite(s.cost)) break;
    double cost = 0.0;
    for (size_t i = 0; i < pts.size(); ++i) {
      ref[i] = std::max(s.x.dot(phi[i]), 1e-300);
      const double e = std::log(ref[i] / y[i]);
      cost += pts[i].weight * e * e;
    }
    if (cost < best.cost) best = {s.x[0], s.x[1], s.x[2], tau_c, cost};
  }
  return best;
}

Coeffs fit_terms(const std::vector<FitPoint>& pts, const std::array<bool, 3>& allowed) {
  if (!allowed[1]) return fit_at(pts, 0.0, allowed);
  // Gauss-Markov peaks at 1.89 tau_c: keep that peak inside the well-measured taus.
  double reliable = 0.0;
  for (const auto& p : pts)
    if (p.weight >= kResolvedDof) reliable = p.tau;
  const double lo = kGmPeakAboveShortest * pts.front().tau / 1.89, hi = reliable / 1.89;
  if (!(hi > lo)) return fit_at(pts, 0.0, {allowed[0], false, allowed[2]});
  Coeffs best = fit_at(pts, 0.0, {allowed[0], false, allowed[2]});
  const int per_decade = 20;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::log10(hi / lo) * per_decade)));
  auto grid = [&](int i) { return lo * std::pow(hi / lo, static_cast<double>(i) / steps); };
  int best_i = -1;
  for (int i = 0; i <= steps; ++i) {
    const Coeffs c = fit_at(pts, grid(i), allowed);
    if (c.cost < best.cost) best = c, best_i = i;
  }
  if (best_i < 0) return best;
  // Golden-section refinement of log tau_c between the best grid point's neighbours.
  double a = std::log(grid(std::max(best_i - 1, 0))),
         b = std::log(grid(std::min(best_i + 1, steps)));
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 30 && b - a > 1e-4; ++it) {
    const double c1 = b - r * (b - a), c2 = a + r * (b - a);
    const Coeffs f1 = fit_at(pts, std::exp(c1), allowed), f2 = fit_at(pts, std::exp(c2), allowed);
    if (f1.cost < best.cost) best = f1;
    if (f2.cost < best.cost) best = f2;
    if (f1.cost < f2.cost)
      b = c2;
    else
      a = c1;
  }
  return best;
}

// Largest share of the model variance a term holds at any well-measured fitted tau.
double max_share(const std::vector<FitPoint>& pts, const Coeffs& c, int term) {
  double share = 0.0;
  for (const auto& p : pts) {
    if (p.weight < kResolvedDof) continue;
    const Eigen::Vector3d phi = basis(p.tau, c.tau_c);
    const Eigen::Vector3d parts{c.a * phi[0], c.c * phi[1], c.k * phi[2]};
    const double total = parts.sum();
    if (total > 0.0) share = std::max(share, parts[term] / total);
  }
  return share;
}

void check_segments(const std::vector<RestSegment>& rest) {
  if (rest.empty()) throw std::invalid_argument("identify_sensor: no rest segment");
  for (size_t s = 0; s < rest.size(); ++s) {
    const RestSegment& r = rest[s];
    const std::string which = "identify_sensor: rest segment " + std::to_string(s) + ": ";
    if (!(r.dt_s > 0.0)) throw std::invalid_argument(which + "dt_s must be > 0");
    if (std::abs(r.dt_s - rest[0].dt_s) > 1e-9 * rest[0].dt_s)
      throw std::invalid_argument(which + "all segments must share one sample period");
    if (r.omega_S.size() < 10) throw std::invalid_argument(which + "needs at least 10 samples");
    if (r.f_S.size() != r.omega_S.size())
      throw std::invalid_argument(which + "omega_S and f_S differ in length");
  }
}

// Allan variance of one axis, pooled over segments: each segment's squared second differences
// summed with its own count, at the cluster sizes of the longest segment.
struct PooledCurve {
  std::vector<AllanPoint> curve;
  std::vector<double> dof;
};
PooledCurve pooled_allan(const std::vector<std::vector<double>>& segs, double dt_s,
                         int per_decade) {
  size_t n_max = 0;
  for (const auto& s : segs) n_max = std::max(n_max, s.size());
  const std::vector<int> clusters = log_spaced_clusters(static_cast<int>(n_max), per_decade);
  std::vector<double> sum(clusters.size(), 0.0), count(clusters.size(), 0.0),
      dof(clusters.size(), 0.0);
  for (const auto& s : segs) {
    const std::vector<AllanPoint> a = allan_deviation(s, dt_s, clusters);
    for (size_t j = 0; j < a.size(); ++j) {
      // Only clusters that fit three times, as log_spaced_clusters does for the longest.
      if (3 * static_cast<size_t>(clusters[j]) > s.size()) break;
      const double c = static_cast<double>(s.size() + 1 - 2 * static_cast<size_t>(clusters[j]));
      sum[j] += a[j].adev * a[j].adev * c;
      count[j] += c;
      dof[j] += static_cast<double>(s.size()) / clusters[j] - 1.0;
    }
  }
  PooledCurve out;
  for (size_t j = 0; j < clusters.size(); ++j) {
    if (count[j] <= 0.0) continue;
    out.curve.push_back({clusters[j] * dt_s, std::sqrt(sum[j] / count[j])});
    out.dof.push_back(std::max(dof[j], 1.0));
  }
  return out;
}

// Allan fit with the points' own degrees of freedom.
AllanFit fit_points(const std::vector<AllanPoint>& curve, const std::vector<double>& dof,
                    double min_tau_s) {
  std::vector<FitPoint> pts;
  for (size_t i = 0; i < curve.size(); ++i)
    if (curve[i].tau_s >= min_tau_s * (1.0 - 1e-12) && curve[i].adev > 0.0)
      pts.push_back({curve[i].tau_s, curve[i].adev * curve[i].adev, dof[i]});
  if (pts.size() < 2) return AllanFit{};  // a constant record: nothing to fit
  // Drop the term that dominates nowhere, refit, until every remaining term dominates somewhere.
  std::array<bool, 3> allowed{true, true, true};
  Coeffs c = fit_terms(pts, allowed);
  for (;;) {
    int worst = -1;
    double worst_share = kResolvedShare;
    for (int t = 1; t < 3; ++t) {
      if (!allowed[t]) continue;
      const double coef = t == 1 ? c.c : c.k;
      const double share = coef > 0.0 ? max_share(pts, c, t) : 0.0;
      if (share < worst_share) worst = t, worst_share = share;
    }
    if (worst < 0) break;
    allowed[worst] = false;
    c = fit_terms(pts, allowed);
  }
  AllanFit f;
  f.N = std::sqrt(c.a);
  f.gm_resolved = allowed[1] && c.c > 0.0;
  f.rw_resolved = allowed[2] && c.k > 0.0;
  if (f.gm_resolved) f.gm_sigma = std::sqrt(c.c), f.gm_tau_s = c.tau_c;
  if (f.rw_resolved) f.K = std::sqrt(c.k);
  return f;
}

InertialIdentification identify_path(const std::vector<std::vector<Eigen::Vector3d>>& data,
                                     const std::vector<Eigen::Vector3d>& expected, double dt_s,
                                     double lsb, const IdentifyOptions& o) {
  InertialIdentification id;
  // Constant bias: mean over every sample of the measured minus the expected value.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double n_total = 0.0;
  for (size_t s = 0; s < data.size(); ++s) {
    for (const auto& v : data[s]) sum += v - expected[s];
    n_total += static_cast<double>(data[s].size());
  }
  id.bias = sum / n_total;

  id.fit_min_tau_s = std::max(o.min_fit_tau_s, 2.0 * dt_s);
  for (int ax = 0; ax < 3; ++ax) {
    std::vector<std::vector<double>> segs;
    for (const auto& d : data) {
      std::vector<double> y(d.size());
      for (size_t i = 0; i < d.size(); ++i) y[i] = d[i][ax];
      segs.push_back(std::move(y));
    }
    const PooledCurve pc = pooled_allan(segs, dt_s, o.clusters_per_decade);
    id.allan[ax] = pc.curve;
    if (pc.curve.empty()) throw std::invalid_argument("identify_sensor: rest data too short");
    id.longest_tau_s = std::max(id.longest_tau_s, pc.curve.back().tau_s);
    const AllanFit f = fit_points(pc.curve, pc.dof, id.fit_min_tau_s);
    id.fit[ax] = f;
    // The log's quantization is white at the sample rate: take its variance off N^2.
    const double nq2 = lsb * lsb / 12.0 * dt_s;
    id.noise_density[ax] = std::sqrt(std::max(f.N * f.N - nq2, 0.0));
    id.gm_sigma[ax] = f.gm_sigma;
    id.gm_tau_s[ax] = f.gm_tau_s;
    id.bias_instability_resolved[ax] = f.gm_resolved;
    id.random_walk_resolved[ax] = f.rw_resolved;
    id.bias_instability[ax] = f.gm_sigma * gauss_markov_peak_adev() / kFlickerFloor;
    id.random_walk[ax] = f.K;
    double min_adev = std::numeric_limits<double>::infinity();
    double k_bound = std::numeric_limits<double>::infinity();
    // Bounds from the well-measured points (all of them if none is).
    const double dof_min = pc.dof.front() >= kResolvedDof ? kResolvedDof : 0.0;
    for (size_t i = 0; i < pc.curve.size(); ++i) {
      if (pc.dof[i] < dof_min) continue;
      const AllanPoint& p = pc.curve[i];
      min_adev = std::min(min_adev, p.adev);
      k_bound = std::min(k_bound, p.adev * std::sqrt(3.0 / p.tau_s));
    }
    id.bias_instability_bound[ax] = min_adev / kFlickerFloor;
    id.random_walk_bound[ax] = k_bound;
  }
  return id;
}

// RMS over the axes where `use` holds (all when empty); 0 if none.
double rms_over(const Eigen::Vector3d& v, const std::array<bool, 3>* use) {
  double s = 0.0;
  int n = 0;
  for (int i = 0; i < 3; ++i)
    if (!use || (*use)[i]) s += v[i] * v[i], ++n;
  return n ? std::sqrt(s / n) : 0.0;
}
double geomean_over(const Eigen::Vector3d& v, const std::array<bool, 3>& use) {
  double s = 0.0;
  int n = 0;
  for (int i = 0; i < 3; ++i)
    if (use[i] && v[i] > 0.0) s += std::log(v[i]), ++n;
  return n ? std::exp(s / n) : 0.0;
}

// Numbers to 9 significant digits, so a file read back gives the same values to 1e-8.
std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
std::string q(double v, const char* unit) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "\"%.9g %s\"", v, unit);
  return buf;
}
std::string q3(const Eigen::Vector3d& v, const char* unit) {
  std::ostringstream o;
  o << "[" << q(v[0], unit) << ", " << q(v[1], unit) << ", " << q(v[2], unit) << "]";
  return o.str();
}
std::string axes(const Eigen::Vector3d& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g", v[0], v[1], v[2]);
  return buf;
}
std::string flags(const std::array<bool, 3>& r) {
  std::ostringstream o;
  for (int i = 0; i < 3; ++i) o << (i ? " " : "") << (r[i] ? "yes" : "no");
  return o.str();
}

// The [icm20602.gyro] or [icm20602.accel] table. Scalars the model keeps per chip (not per axis)
// are the RMS over the axes that resolved them; the time constant is their geometric mean.
void write_path(std::ostringstream& o, const char* name, const InertialIdentification& p,
                const char* U, const char* Ud, const char* Urw) {
  const bool any_gm = p.bias_instability_resolved[0] || p.bias_instability_resolved[1] ||
                      p.bias_instability_resolved[2];
  const bool any_rw =
      p.random_walk_resolved[0] || p.random_walk_resolved[1] || p.random_walk_resolved[2];
  o << "\n[icm20602." << name << "]\n";
  o << "# per axis x y z: N [" << Ud << "] " << axes(p.noise_density) << "\n";
  o << "#   B [" << U << "] " << axes(p.bias_instability) << " (resolved "
    << flags(p.bias_instability_resolved) << "; bound " << axes(p.bias_instability_bound) << ")\n";
  o << "#   K [" << Urw << "] " << axes(p.random_walk) << " (resolved "
    << flags(p.random_walk_resolved) << "; bound " << axes(p.random_walk_bound) << ")\n";
  o << "#   Gauss-Markov sigma [" << U << "] " << axes(p.gm_sigma) << ", tau [s] "
    << axes(p.gm_tau_s) << "\n";
  o << "noise_density = " << q(rms_over(p.noise_density, nullptr), Ud) << "\n";
  o << "bias = " << q3(p.bias, U) << "\n";
  o << "turn_on_bias_sigma = " << q(0.0, U)
    << "  # one power-on's log: the spread between power-ons is not in it\n";
  o << "bias_instability = " << q(rms_over(p.gm_sigma, &p.bias_instability_resolved), U)
    << (any_gm ? "  # Gauss-Markov sigma: its Allan peak is 0.664 B\n"
               : "  # not resolved by the rest data\n");
  o << "bias_instability_tau = "
    << q(any_gm ? geomean_over(p.gm_tau_s, p.bias_instability_resolved) : 100.0, "s") << "\n";
  o << "random_walk = " << q(rms_over(p.random_walk, &p.random_walk_resolved), Urw)
    << (any_rw ? "\n" : "  # not resolved by the rest data\n");
}

}  // namespace

double gauss_markov_avar(double tau_s, double tau_c_s) {
  const double x = tau_s / tau_c_s;
  if (x < 1e-3) return 2.0 * x / 3.0 - x * x / 2.0;  // series: the closed form cancels here
  const double bracket = 1.0 - (3.0 - 4.0 * std::exp(-x) + std::exp(-2.0 * x)) / (2.0 * x);
  return 2.0 / x * bracket;
}

double gauss_markov_peak_adev() {
  // Golden-section search of sqrt(g) over x = tau / tau_c in [0.1, 10].
  static const double peak = [] {
    double a = std::log(0.1), b = std::log(10.0);
    const double r = (std::sqrt(5.0) - 1.0) / 2.0;
    auto f = [](double lx) { return gauss_markov_avar(std::exp(lx), 1.0); };
    for (int i = 0; i < 200; ++i) {
      const double c = b - r * (b - a), d = a + r * (b - a);
      if (f(c) > f(d))
        b = d;
      else
        a = c;
    }
    return std::sqrt(f(0.5 * (a + b)));
  }();
  return peak;
}

AllanFit fit_allan(const std::vector<AllanPoint>& curve, double n_samples, double min_tau_s) {
  std::vector<double> dof;
  if (curve.empty()) return AllanFit{};
  const double dt = curve.front().tau_s;  // the first cluster is one sample
  for (const auto& p : curve) dof.push_back(std::max(n_samples * dt / p.tau_s - 1.0, 1.0));
  return fit_points(curve, dof, min_tau_s);
}

double allan_model_adev(const AllanFit& f, double tau_s) {
  double v = f.N * f.N / tau_s + f.K * f.K * tau_s / 3.0;
  if (f.gm_tau_s > 0.0) v += f.gm_sigma * f.gm_sigma * gauss_markov_avar(tau_s, f.gm_tau_s);
  return std::sqrt(v);
}

SensorIdentification identify_sensor(const std::vector<RestSegment>& rest,
                                     const std::vector<Eigen::Vector3d>& undisturbed_m_W,
                                     const IdentifyOptions& o) {
  check_segments(rest);
  SensorIdentification id;
  const double dt = rest[0].dt_s;
  id.rate_hz = 1.0 / dt;

  std::vector<std::vector<Eigen::Vector3d>> gyro, accel;
  std::vector<Eigen::Vector3d> zero, f_expected;
  for (const auto& r : rest) {
    gyro.push_back(r.omega_S);
    accel.push_back(r.f_S);
    zero.push_back(Eigen::Vector3d::Zero());
    // At rest f_S = R_SW (a_W - g_W) = R_SW (-g_W).
    f_expected.push_back(r.q_WS.normalized().conjugate() * kMinusG_W);
    id.rest_duration_s += static_cast<double>(r.omega_S.size()) * dt;
  }
  id.gyro = identify_path(gyro, zero, dt, o.gyro_lsb_rad_s, o);
  id.accel = identify_path(accel, f_expected, dt, o.accel_lsb_m_s2, o);

  // Magnetometer noise: per-segment spread about the segment's mean, pooled; quantization off.
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  double dof = 0.0;
  // Field: every rest sample rotated into ENU, and the undisturbed moving samples.
  Eigen::Vector3d m_W_sum = Eigen::Vector3d::Zero();
  double norm_sum = 0.0, dip_sum = 0.0;
  int n_field = 0;
  auto add_field = [&](const Eigen::Vector3d& m_W) {
    const double n = m_W.norm();
    if (!(n > 0.0)) return;
    m_W_sum += m_W;
    norm_sum += n;
    dip_sum += std::asin(std::clamp(-m_W.z() / n, -1.0, 1.0));
    ++n_field;
  };
  for (const auto& r : rest) {
    if (r.m_S.size() < 2) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& m : r.m_S) mean += m;
    mean /= static_cast<double>(r.m_S.size());
    for (const auto& m : r.m_S) ss += (m - mean).cwiseAbs2();
    dof += static_cast<double>(r.m_S.size() - 1);
    const Eigen::Matrix3d R_WS = r.q_WS.normalized().toRotationMatrix();
    for (const auto& m : r.m_S) add_field(R_WS * m);
  }
  if (dof > 0.0) {
    const double q2 = o.mag_lsb_uT * o.mag_lsb_uT / 12.0;
    for (int i = 0; i < 3; ++i)
      id.mag_noise_axes_uT[i] = std::sqrt(std::max(ss[i] / dof - q2, 0.0));
    id.mag_noise_uT = rms_over(id.mag_noise_axes_uT, nullptr);
  }
  for (const auto& m : undisturbed_m_W) add_field(m);
  id.field_samples = n_field;
  if (n_field > 0) {
    id.field_W_uT = m_W_sum / n_field;
    id.field_norm_uT = norm_sum / n_field;
    id.field_dip_rad = dip_sum / n_field;
  }
  return id;
}

void write_sensor_params(const SensorIdentification& id, const std::string& path) {
  constexpr double kRadToDeg = 180.0 / std::numbers::pi;
  std::ostringstream o;
  o << "# Sensor parameters identified from a log (sim/sensors/identify.hpp, docs/sensors.md).\n";
  o << "# Rest data " << num(id.rest_duration_s) << " s at " << num(id.rate_hz)
    << " Hz; Allan curve up to tau = " << num(id.gyro.longest_tau_s) << " s, fitted from "
    << num(id.gyro.fit_min_tau_s) << " s.\n";
  o << "# Terms not resolved by that length are 0 here (with their upper bounds in the "
       "comments);\n";
  o << "# keys not written (scale, cross-axis, temperature, DLPF, range) keep the model's "
       "defaults.\n";
  o << "\n[icm20602]\n";
  write_path(o, "gyro", id.gyro, "rad/s", "rad/s/sqrtHz", "rad/s/sqrts");
  write_path(o, "accel", id.accel, "m/s^2", "m/s^2/sqrtHz", "m/s^2/sqrts");
  o << "\n[ak8975]\n";
  o << "# per axis [uT]: " << axes(id.mag_noise_axes_uT) << "\n";
  o << "noise = " << q(id.mag_noise_uT, "uT") << "\n";
  o << "\n[field]\n";
  o << "# |m_W| " << num(id.field_norm_uT) << " uT, dip " << num(id.field_dip_rad * kRadToDeg)
    << " deg (positive down), from " << id.field_samples << " samples\n";
  o << "field_W = " << q3(id.field_W_uT, "uT") << "  # mean field in ENU\n";
  io::write_file_atomically(path, o.str());
}

SensorFile load_sensor_file(const std::string& path) {
  if (is_kalibr_yaml_path(path)) {
    SensorFile out;
    out.imu = load_kalibr_imu_yaml(path);
    return out;
  }
  const toml::table t = io::parse_toml_file(path);
  io::TableReader root(t, path, "");
  root.only({"icm20602", "ak8975", "field"});
  SensorFile out;
  if (auto imu = root.sub("icm20602"))
    out.imu = load_icm20602_params(imu->table(), path, Icm20602Params{}, "icm20602");
  if (auto mag = root.sub("ak8975"))
    out.mag = load_ak8975_params(mag->table(), path, Ak8975Params{}, "ak8975");
  if (auto f = root.sub("field")) {
    out.field_W_uT = f->vector3("field_W", io::Dimension::kMagneticField, out.field_W_uT);
    f->finish();
  }
  return out;
}

void write_allan_csv(const SensorIdentification& id, const std::string& path) {
  const std::array<const InertialIdentification*, 2> paths{&id.gyro, &id.accel};
  const std::array<const char*, 2> names{"gyro", "accel"};
  const std::array<const char*, 2> units{"rad/s", "m/s^2"};
  const std::array<const char*, 2> suffixes{"_rad_s", "_m_s2"};  // of the columns' names
  const char* ax = "xyz";
  std::ostringstream o;
  for (int p = 0; p < 2; ++p)
    for (int a = 0; a < 3; ++a) {
      const InertialIdentification& d = *paths[p];
      o << "# " << names[p] << "_" << ax[a] << " N=" << num(d.fit[a].N)
        << " N_analog=" << num(d.noise_density[a]) << " B=" << num(d.bias_instability[a])
        << " K=" << num(d.random_walk[a]) << " gm_sigma=" << num(d.gm_sigma[a])
        << " gm_tau=" << num(d.gm_tau_s[a]) << " B_bound=" << num(d.bias_instability_bound[a])
        << " K_bound=" << num(d.random_walk_bound[a]) << " fit_min_tau=" << num(d.fit_min_tau_s)
        << " unit=" << units[p] << "\n";
    }
  o << "tau_s";
  for (int p = 0; p < 2; ++p)
    for (int a = 0; a < 3; ++a)
      o << "," << names[p] << "_" << ax[a] << suffixes[p] << "," << names[p] << "_" << ax[a]
        << "_fit" << suffixes[p];
  o << "\n";
  const size_t rows = id.gyro.allan[0].size();
  for (size_t i = 0; i < rows; ++i) {
    const double tau = id.gyro.allan[0][i].tau_s;
    o << num(tau);
    for (int p = 0; p < 2; ++p)
      for (int a = 0; a < 3; ++a) {
        const auto& c = paths[p]->allan[a];
        o << "," << (i < c.size() ? num(c[i].adev) : std::string("nan")) << ","
          << num(allan_model_adev(paths[p]->fit[a], tau));
      }
    o << "\n";
  }
  io::write_file_atomically(path, o.str());
}

}  // namespace armtwin::sim::sensors
