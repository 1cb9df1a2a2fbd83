// Pixel-space checks of the arm view: the arm and its ghost appear where the model puts them.
#include "render_test_util.hpp"
#include "sim/render/arm_view.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

namespace armtwin::sim::render {
namespace {

using test::count_near;
using test::is_arm;
using test::is_arm_or_node;
using test::is_ghost;
using test::project;

constexpr int kW = 320, kH = 240;

const models::ArmModel& arm() {
  static const models::ArmModel a = models::load_arm_urdf("models/arm.urdf");
  return a;
}

RenderOptions fast_options() {
  RenderOptions o;
  o.multisamples = 0;  // crisp class boundaries
  o.time_label = false;
  return o;
}

TruthSample pose(std::array<double, 5> q) {
  TruthSample s;
  s.joint_count = 5;
  for (int i = 0; i < 5; ++i) s.q_joint[i] = q[i];
  return s;
}

// Elbow and wrist centres in W from the URDF chain (fk_link of the links plus the joint origins).
struct Points {
  Eigen::Vector3d elbow, wrist;
};
Points arm_points(const TruthSample& s) {
  const std::span<const double> q(s.q_joint.data(), 5);
  const auto* elbow = arm().find_joint("elbow_flexion");
  const auto* wrist = arm().find_joint(models::kWristJoint);
  return {models::fk_link(arm(), elbow->parent_link, q) * elbow->X_PJ.translation(),
          models::fk_link(arm(), wrist->parent_link, q) * wrist->X_PJ.translation()};
}

// Node attitudes of a pose for mounts without misalignment (S = segment frame).
EstimateQ node_q_WS(const TruthSample& s) {
  const std::span<const double> q(s.q_joint.data(), 5);
  return {Eigen::Quaterniond(models::fk_link(arm(), models::kUpperArmLink, q).linear()),
          Eigen::Quaterniond(models::fk_link(arm(), models::kForearmLink, q).linear())};
}

TEST(ArmView, GivenKnownPoseWhenRenderedThenArmPixelsAtProjectedJointsAndNoneFarAway) {
  // GIVEN a bent, raised and abducted arm and the default camera
  ArmView view(arm(), models::SceneOptions{}, kW, kH, fast_options());
  const TruthSample s = pose({0.5, 0.6, 0.3, 1.1, 0.7});
  const Camera cam = Camera::arm_default();
  const Points pts = arm_points(s);
  const Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();
  // WHEN it is rendered without an estimate
  const Image img = view.render(s, nullptr, cam);
  ASSERT_EQ(img.width, kW);
  ASSERT_EQ(img.height, kH);
  // THEN the projected mid-upper-arm, elbow, mid-forearm and wrist are arm-coloured
  // (5 of the 9 pixels around each; the capsules are >= 5 px wide here)
  const Eigen::Vector3d probes[4] = {0.5 * (shoulder + pts.elbow), pts.elbow,
                                     0.5 * (pts.elbow + pts.wrist), pts.wrist};
  std::vector<Eigen::Vector2d> on_arm;
  for (const auto& p : probes) {
    Eigen::Vector2d px;
    ASSERT_TRUE(project(cam, kW, kH, p, px));
    ASSERT_TRUE(px.x() > 2 && px.y() > 2 && px.x() < kW - 2 && px.y() < kH - 2) << px.transpose();
    EXPECT_GE(count_near(img, px, 1, is_arm), 5) << "probe at pixel " << px.transpose();
  }
  // AND no arm colour farther than 25 px from the projected bones (the hand reaches ~12 px past
  // the wrist at this distance)
  std::vector<Eigen::Vector2d> bone;
  for (int i = 0; i <= 40; ++i) {
    const double a = i / 40.0;
    Eigen::Vector2d px;
    project(cam, kW, kH, (1 - a) * shoulder + a * pts.elbow, px);
    bone.push_back(px);
    project(cam, kW, kH, (1 - a) * pts.elbow + a * (pts.wrist + 0.2 * (pts.wrist - pts.elbow)), px);
    bone.push_back(px);
  }
  int far_arm = 0, near_arm = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      double d = 1e9;
      for (const auto& b : bone) d = std::min(d, (b - Eigen::Vector2d(x + 0.5, y + 0.5)).norm());
      if (is_arm(img.at(x, y))) (d > 25 ? far_arm : near_arm)++;
    }
  EXPECT_EQ(far_arm, 0);
  EXPECT_GT(near_arm, 200);  // the arm is really there, not a few stray pixels
  // AND no ghost is drawn without an estimate: none near the true arm, none near the zero pose
  // where the hidden ghost bodies start (the blue z marker of the world axes is elsewhere)
  const Points zero = arm_points(pose({0, 0, 0, 0, 0}));
  for (int i = 0; i <= 40; ++i) {
    Eigen::Vector2d px;
    project(cam, kW, kH, (i / 40.0) * zero.wrist, px);
    bone.push_back(px);
  }
  int ghost = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      double d = 1e9;
      for (const auto& b : bone) d = std::min(d, (b - Eigen::Vector2d(x + 0.5, y + 0.5)).norm());
      ghost += d < 25 && is_ghost(img.at(x, y));
    }
  EXPECT_EQ(ghost, 0);
}

TEST(ArmView, GivenCameraMovedWhenRenderedThenArmFollowsTheProjection) {
  // GIVEN the zero pose (arm along +x) seen from the side (-y) and from above
  ArmView view(arm(), models::SceneOptions{}, kW, kH, fast_options());
  const TruthSample s = pose({0, 0, 0, 0, 0});
  const Points pts = arm_points(s);
  Camera side{Eigen::Vector3d(0.3, 0, 0), 1.2, 90.0, 0.0, 45.0};
  Camera top{Eigen::Vector3d(0.3, 0, 0), 1.2, 90.0, -89.0, 30.0};
  for (const Camera& cam : {side, top}) {
    // WHEN rendered
    const Image img = view.render(s, nullptr, cam);
    // THEN the elbow and wrist are where the pinhole model puts them
    for (const auto& p : {pts.elbow, pts.wrist}) {
      Eigen::Vector2d px;
      ASSERT_TRUE(project(cam, kW, kH, p, px));
      EXPECT_GE(count_near(img, px, 1, is_arm_or_node), 5)
          << "elev " << cam.elevation_deg << " px " << px.transpose();
    }
    // AND 40 px above the elbow (in the image) is not arm
    Eigen::Vector2d px;
    project(cam, kW, kH, pts.elbow, px);
    EXPECT_EQ(count_near(img, px - Eigen::Vector2d(0, 40), 2, is_arm), 0);
  }
}

TEST(ArmView, GivenEstimateRotated90DegWhenRenderedThenGhostAtEstimatedElbowOnly) {
  // GIVEN a pose and an estimate turned 90 deg about world y (forward-pointing arm -> hanging)
  ArmView view(arm(), models::SceneOptions{}, kW, kH, fast_options());
  const TruthSample s = pose({0.2, -0.3, 0.0, 0.6, 0.0});
  const Camera cam = Camera::arm_default();
  const EstimateQ truth_q = node_q_WS(s);
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()));
  const EstimateQ turned{turn * truth_q[0], turn * truth_q[1]};
  const Points pts = arm_points(s);
  // the estimated elbow and mid-forearm: shoulder at the origin, both segments turned
  const Eigen::Vector3d est_elbow = turn * pts.elbow;
  const Eigen::Vector3d est_mid_forearm = turn * (0.5 * (pts.elbow + pts.wrist));
  Eigen::Vector2d px_elbow, px_mid, px_true_elbow;
  ASSERT_TRUE(project(cam, kW, kH, est_elbow, px_elbow));
  ASSERT_TRUE(project(cam, kW, kH, est_mid_forearm, px_mid));
  ASSERT_TRUE(project(cam, kW, kH, pts.elbow, px_true_elbow));
  ASSERT_GT((px_elbow - px_true_elbow).norm(), 30.0);  // the test needs them apart on screen
  // WHEN rendered with the turned estimate
  const Image turned_img = view.render(s, &turned, cam);
  // THEN the estimate's projected elbow and mid-forearm are ghost-coloured
  EXPECT_GE(count_near(turned_img, px_elbow, 1, is_ghost), 5) << px_elbow.transpose();
  EXPECT_GE(count_near(turned_img, px_mid, 1, is_ghost), 5) << px_mid.transpose();
  // AND the true arm still shows at its elbow (through or beside the ghost)
  EXPECT_GE(count_near(turned_img, px_true_elbow, 1,
                       [](const uint8_t* p) {
                         return p[0] >
                                p[2] + 20;  // orange, possibly tinted by the translucent ghost
                       }),
            5);
  // WHEN rendered with the estimate equal to the truth
  const Image same_img = view.render(s, &truth_q, cam);
  // THEN there is no ghost where the turned estimate had its elbow, and the ghost covers the arm
  EXPECT_EQ(count_near(same_img, px_elbow, 2, is_ghost), 0);
  EXPECT_EQ(count_near(same_img, px_mid, 2, is_ghost), 0);
  EXPECT_GE(count_near(same_img, px_true_elbow, 2, is_ghost), 1);
}

TEST(ArmView, GivenMisalignedMountWhenEstimateIsTrueSensorAttitudeThenGhostOnTheArm) {
  // GIVEN a node mounted 30 deg rolled and 10 deg yawed on the upper arm
  models::SceneOptions so;
  so.upper_arm.misalignment_rpy_rad = {30 * std::numbers::pi / 180, 0, 10 * std::numbers::pi / 180};
  ArmView view(arm(), so, kW, kH, fast_options());
  const TruthSample s = pose({0.3, 0.2, 0.1, 0.8, 0.2});
  // WHEN the estimate is the true sensor attitude q_WS = q_WU * q_US
  EstimateQ q = node_q_WS(s);
  const Eigen::Quaterniond q_US = Eigen::Quaterniond(
      Eigen::AngleAxisd(so.upper_arm.misalignment_rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(so.upper_arm.misalignment_rpy_rad.x(), Eigen::Vector3d::UnitX()));
  q[0] = q[0] * q_US;
  // THEN the estimated segment poses equal the true ones (the mount is taken out)
  const ArmPose t = view.true_pose(s), e = view.estimated_pose(q);
  EXPECT_LT((t.X_WU.linear() - e.X_WU.linear()).norm(), 1e-12);
  EXPECT_LT((t.X_WF.translation() - e.X_WF.translation()).norm(), 1e-12);
  EXPECT_LT((t.X_WF.linear() - e.X_WF.linear()).norm(), 1e-12);
}

TEST(ArmView, GivenRigTruthWhenRenderedByArmViewThenThrows) {
  ArmView view(arm(), models::SceneOptions{}, 64, 48, fast_options());
  TruthSample s;
  s.joint_count = 1;
  EXPECT_THROW(view.render(s, nullptr, Camera::arm_default()), std::invalid_argument);
}

TEST(RigView, GivenPlatformTurned90DegWhenRenderedThenPlatformEndAndGhostWhereExpected) {
  // GIVEN the rig about z, the platform (0.20 m long along its x) turned by +90 deg, seen from
  // above; the estimate says it is at 0 deg
  models::RigParams rig;
  RigView view(rig, models::SceneOptions{}, kW, kH, fast_options());
  TruthSample s;
  s.joint_count = 1;
  s.q_joint[0] = std::numbers::pi / 2;
  const Camera cam{Eigen::Vector3d::Zero(), 0.6, 90.0, -89.0, 45.0};
  const EstimateQ at_zero{Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity()};
  // WHEN rendered with that estimate
  const Image img = view.render(s, &at_zero, cam);
  // THEN near the true platform's end (0, 0.085, 0.005) there is no ghost, near the estimate's
  // end (0.085, 0, 0.005) there is
  Eigen::Vector2d px_true, px_est;
  ASSERT_TRUE(project(cam, kW, kH, Eigen::Vector3d(0, 0.085, 0.005), px_true));
  ASSERT_TRUE(project(cam, kW, kH, Eigen::Vector3d(0.085, 0, 0.005), px_est));
  EXPECT_GE(count_near(img, px_est, 1, is_ghost), 5);
  EXPECT_EQ(count_near(img, px_true, 1, is_ghost), 0);
  // AND the true platform (blue-grey, lighter than the floor: red > 125 of 255) is at its end
  EXPECT_GE(
      count_near(img, px_true, 1, [](const uint8_t* p) { return p[0] > 125 && !is_ghost(p); }), 5);
}

TEST(Views, GivenTwoViewsOfDifferentSizesWhenRenderedInTurnThenEachDrawsItsOwnScene) {
  // GIVEN an arm view and a rig view alive in the same thread (two OSMesa contexts)
  ArmView a(arm(), models::SceneOptions{}, 96, 72, fast_options());
  RigView r(models::RigParams{}, models::SceneOptions{}, 64, 48, fast_options());
  const TruthSample arm_pose = pose({0.5, 0.6, 0.3, 1.1, 0.7});
  TruthSample rig_pose;
  rig_pose.joint_count = 1;
  // WHEN they render alternately
  const Image a1 = a.render(arm_pose, nullptr, Camera::arm_default());
  const Image r1 = r.render(rig_pose, nullptr, Camera::rig_default());
  const Image a2 = a.render(arm_pose, nullptr, Camera::arm_default());
  // THEN each image has its view's size and the arm picture does not change in between
  EXPECT_EQ(r1.width, 64);
  EXPECT_EQ(r1.height, 48);
  EXPECT_EQ(a2.width, 96);
  EXPECT_EQ(a1.rgb, a2.rgb);
  int arm_px = 0;
  for (int y = 0; y < a2.height; ++y)
    for (int x = 0; x < a2.width; ++x) arm_px += is_arm(a2.at(x, y));
  EXPECT_GT(arm_px, 10);
}

}  // namespace
}  // namespace armtwin::sim::render
