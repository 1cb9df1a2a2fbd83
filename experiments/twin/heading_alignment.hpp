// `armtwin twin --align-heading`: a real wearer faces any compass direction, the model faces +x.
// The wearer holds the model's zero pose (models/arm.urdf at zero joint angles) while the stream
// starts; the frame kAlignAfterS into it (the filters settled) gives the turn about W's vertical
// that takes the two node attitudes onto the zero-pose IMU site attitudes. Every later attitude
// is shown turned by it (q_aligned = q_align * q_WS): the picture, mirror.csv and the web view.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <optional>

namespace armtwin::experiments::twin {

// How far into the stream the zero pose is read [s].
inline constexpr double kAlignAfterS = 0.5;

// The IMU sites' attitudes R_WS in the model's zero pose: upper arm, forearm.
using ZeroPoseSites = std::array<Eigen::Matrix3d, 2>;

// The mean of the two nodes' heading offsets (as unit vectors, so +-180 deg average correctly):
// a rotation about +z.
Eigen::Quaterniond heading_alignment(const ZeroPoseSites& zero_WS, const Eigen::Quaterniond& q_WS_upper,
                                     const Eigen::Quaterniond& q_WS_fore);

// The angle of such a turn about +z [deg], in (-180, 180].
double heading_alignment_deg(const Eigen::Quaterniond& q_align);

}  // namespace armtwin::experiments::twin
