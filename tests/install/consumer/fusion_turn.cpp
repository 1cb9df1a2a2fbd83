// The firmware's Mahony-EKF from the installed armtwin::fusion, on a node rolled 30 deg about x
// and turning about the vertical at 0.5 rad/s for 1 s: the inputs and the expected attitude are
// written out by hand (README, "Frames and units": world ENU, q_WS = Rz(yaw) Rx(roll)).
#include "fusion/mahony_ekf.hpp"

#include <cmath>
#include <cstdio>

int main() {
  using Vec3 = armtwin::fusion::Vec3<double>;
  const double g_mps2 = 9.80665, roll_rad = 30.0 * M_PI / 180.0, rate_rad_s = 0.5, dt_s = 0.001;
  const double s_r = std::sin(roll_rad), c_r = std::cos(roll_rad);
  armtwin::fusion::MahonyEkf<double> filter(armtwin::fusion::MahonyEkfParams<double>{}, dt_s);
  const int n = 1000;
  for (int i = 0; i <= n; ++i) {
    // q_WS = Rz(psi) Rx(roll): v_S = Rx^T Rz^T v_W. Gravity's reaction (0, 0, g) and the turn
    // (0, 0, rate) are vertical, so Rz leaves them; the field m_W = (0, 20, -40) uT (north,
    // dipping) turns to (20 sin psi, 20 cos psi, -40) first.
    const double psi_rad = rate_rad_s * dt_s * i;
    const double mx = 20.0 * std::sin(psi_rad), my = 20.0 * std::cos(psi_rad), mz = -40.0;
    const Vec3 omega_S(0.0, rate_rad_s * s_r, rate_rad_s * c_r);
    const Vec3 f_S(0.0, g_mps2 * s_r, g_mps2 * c_r);
    const Vec3 m_S(mx, c_r * my + s_r * mz, -s_r * my + c_r * mz);
    filter.update(omega_S, f_S, m_S);
  }
  // After the last sample, t = 1 s: roll 30 deg, pitch 0, yaw 0.5 rad.
  const auto e = filter.eulerAfter();
  const double tol_rad = 1e-3;
  std::printf("roll %.5f pitch %.5f yaw %.5f rad (expected %.5f 0 %.5f)\n", e.roll_rad, e.pitch_rad,
              e.yaw_rad, roll_rad, rate_rad_s * dt_s * n);
  const bool ok = filter.initialised() && std::abs(e.roll_rad - roll_rad) < tol_rad &&
                  std::abs(e.pitch_rad) < tol_rad &&
                  std::abs(e.yaw_rad - rate_rad_s * dt_s * n) < tol_rad;
  return ok ? 0 : 1;
}
