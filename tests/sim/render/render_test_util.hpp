// Helpers shared by the render tests: an independent pinhole projection of MuJoCo's free camera
// and colour classes of the rendered materials.
#pragma once

#include "sim/render/arm_view.hpp"

#include <Eigen/Core>

#include <cmath>
#include <numbers>

namespace armtwin::sim::render::test {

// Pixel position (x right, y down, pixel centres at +0.5) of a world point for a free camera
// with lookat, distance, azimuth, elevation and vertical field of view; worked out from the
// camera's definition (eye = lookat - distance * forward, up in the vertical plane), not from
// MuJoCo. Returns false behind the camera.
inline bool project(const Camera& c, int width, int height, const Eigen::Vector3d& p_W,
                    Eigen::Vector2d& px) {
  const double az = c.azimuth_deg * std::numbers::pi / 180.0;
  const double el = c.elevation_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d fwd(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3d eye = c.lookat_W_m - c.distance_m * fwd;
  const Eigen::Vector3d right = fwd.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(fwd);
  const Eigen::Vector3d v = p_W - eye;
  const double depth = v.dot(fwd);
  if (depth <= 0) return false;
  const double f_px = 0.5 * height / std::tan(0.5 * c.fovy_deg * std::numbers::pi / 180.0);
  px.x() = 0.5 * width + f_px * v.dot(right) / depth;
  px.y() = 0.5 * height - f_px * v.dot(up) / depth;
  return true;
}

// Lit orange of the true segments and the hand (r > g > b by clear margins).
inline bool is_arm(const uint8_t* p) {
  return p[0] > 90 && p[0] > p[1] + 30 && p[1] > p[2] + 15;
}
// The green node box seen in front of a joint (from above, perspective puts it over the wrist).
inline bool is_node(const uint8_t* p) {
  return p[1] > 120 && p[1] > p[0] + 60 && p[1] > p[2] + 60;
}
inline bool is_arm_or_node(const uint8_t* p) {
  return is_arm(p) || is_node(p);
}
// The translucent blue ghost over anything in the scene (grey floor, background, orange arm).
inline bool is_ghost(const uint8_t* p) {
  return p[2] > p[0] + 40;
}

// How many pixels of the (2r+1)^2 window around px satisfy pred.
template <class Pred>
int count_near(const Image& img, const Eigen::Vector2d& px, int r, Pred pred) {
  int n = 0;
  const int cx = static_cast<int>(std::floor(px.x())), cy = static_cast<int>(std::floor(px.y()));
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x)
      if (x >= 0 && y >= 0 && x < img.width && y < img.height && pred(img.at(x, y))) ++n;
  return n;
}

}  // namespace armtwin::sim::render::test
