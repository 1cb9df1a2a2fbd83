#include "experiments/twin/web/web_json.hpp"

#include "models/arm_model.hpp"
#include "sim/io/text_io.hpp"

#include <cmath>

namespace armtwin::experiments::twin::web_json {

double rounded(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }

json counters_json(const IngestCounters& c) {
  return json{{"bytes", c.bytes},
              {"accepted", c.accepted},
              {"rejected", c.rejected},
              {"other_types", c.other_types},
              {"gaps", c.gaps},
              {"longest_gap_us", c.longest_gap_us},
              {"time_backwards", c.time_backwards},
              {"link",
               {{"frames", c.link.frames},
                {"garbage_bytes", c.link.garbage_bytes},
                {"bad_header", c.link.bad_header},
                {"crc_errors", c.link.crc_errors},
                {"truncated", c.link.truncated},
                {"lost", c.link.lost},
                {"out_of_order", c.link.out_of_order}}}};
}

json server_json(const WebViewCounters& c) {
  return json{{"connections", c.accepted}, {"refused", c.refused}, {"timed_out", c.timed_out}};
}

// Column arrays, one entry per point; point k has index first + k (the feed's indices are
// consecutive). Angles [deg], t [s] since the session's first frame.
json points_json(const std::vector<LivePoint>& points) {
  json t = json::array(), elbow = json::array(), pronation = json::array(),
       carrying = json::array(), elbow_paper = json::array(), flags = json::array();
  json ua[3] = {json::array(), json::array(), json::array()};
  json fa[3] = {json::array(), json::array(), json::array()};
  for (const LivePoint& p : points) {
    t.push_back(rounded(p.t_s, 1e6));
    elbow.push_back(rounded(p.elbow_flexion_deg, 1e3));
    pronation.push_back(rounded(p.pronation_deg, 1e3));
    carrying.push_back(rounded(p.carrying_deg, 1e3));
    elbow_paper.push_back(rounded(p.elbow_flexion_paper_deg, 1e3));
    for (int k = 0; k < 3; ++k) {
      ua[k].push_back(rounded(p.ua_rpy_deg[k], 1e3));
      fa[k].push_back(rounded(p.fa_rpy_deg[k], 1e3));
    }
    flags.push_back(p.flags);
  }
  const auto quat = [](const float* q) {
    return json::array({rounded(q[0], 1e6), rounded(q[1], 1e6), rounded(q[2], 1e6),
                        rounded(q[3], 1e6)});
  };
  json q_WU = json::array(), q_WF = json::array();
  bool any_truth = false;
  for (const LivePoint& p : points) {
    q_WU.push_back(quat(p.q_WU));
    q_WF.push_back(quat(p.q_WF));
    any_truth = any_truth || p.has_truth;
  }
  json out{{"count", points.size()},
           {"first", points.empty() ? json(nullptr) : json(points.front().index)},
           {"last", points.empty() ? json(nullptr) : json(points.back().index)},
           {"t_s", std::move(t)},
           {"elbow_flexion_deg", std::move(elbow)},
           {"pronation_deg", std::move(pronation)},
           {"carrying_deg", std::move(carrying)},
           {"elbow_flexion_paper_deg", std::move(elbow_paper)},
           {"ua_roll_deg", std::move(ua[0])},
           {"ua_pitch_deg", std::move(ua[1])},
           {"ua_yaw_deg", std::move(ua[2])},
           {"fa_roll_deg", std::move(fa[0])},
           {"fa_pitch_deg", std::move(fa[1])},
           {"fa_yaw_deg", std::move(fa[2])},
           {"flags", std::move(flags)},
           {"q_WU", std::move(q_WU)},
           {"q_WF", std::move(q_WF)}};
  // The truth columns only from a source that knows it; null for a point without.
  if (any_truth) {
    json tu = json::array(), tf = json::array(), te = json::array(), tp = json::array();
    for (const LivePoint& p : points) {
      tu.push_back(p.has_truth ? quat(p.q_WU_true) : json(nullptr));
      tf.push_back(p.has_truth ? quat(p.q_WF_true) : json(nullptr));
      te.push_back(p.has_truth ? json(rounded(p.elbow_flexion_true_deg, 1e3)) : json(nullptr));
      tp.push_back(p.has_truth ? json(rounded(p.pronation_true_deg, 1e3)) : json(nullptr));
    }
    out["q_WU_true"] = std::move(tu);
    out["q_WF_true"] = std::move(tf);
    out["elbow_flexion_true_deg"] = std::move(te);
    out["pronation_true_deg"] = std::move(tp);
  }
  return out;
}

namespace {

json vec_json(const Eigen::Vector3d& v) {
  return json::array({rounded(v.x(), 1e9), rounded(v.y(), 1e9), rounded(v.z(), 1e9)});
}

json quat_json(const Eigen::Quaterniond& q) {
  return json::array({rounded(q.w(), 1e9), rounded(q.x(), 1e9), rounded(q.y(), 1e9),
                      rounded(q.z(), 1e9)});
}

json pose_json(const Eigen::Isometry3d& X) {
  return json{{"p_m", vec_json(X.translation())},
              {"q_wxyz", quat_json(Eigen::Quaterniond(X.linear()).normalized())}};
}

}  // namespace

// What the page builds the arm from: the URDF text (it draws each link's <visual>s), and, worked
// out here with the model's own kinematics in the zero pose, the segment each link moves with
// ("upper_arm", "forearm", or "world" for the fixed ones before the shoulder) and its pose in that
// segment's frame, where each segment's frame sits (the shoulder in W, the elbow in the upper
// arm's frame), and each node's sensor frame S in its segment's frame (as models/scene.cpp puts
// the IMU sites). The page sets a segment's attitude from its node's, q_WB = q_WS * q_BS^-1.
json arm_json(const std::string& urdf_path, const models::NodeMount& upper,
              const models::NodeMount& fore) {
  if (urdf_path.empty()) return json{{"available", false}};
  const models::ArmModel arm = models::load_arm_urdf(urdf_path);
  const std::string urdf = sim::io::read_whole_file(urdf_path).value_or("");
  const std::vector<double> zero(arm.joints.size(), 0.0);
  const std::string ua(models::kUpperArmLink), fa(models::kForearmLink);
  const Eigen::Isometry3d X_WU = models::fk_link(arm, ua, zero);
  const Eigen::Isometry3d X_WF = models::fk_link(arm, fa, zero);
  json links = json::object();
  for (const models::LinkSpec& l : arm.links) {
    // The first of forearm, upper_arm met walking up from the link; none: fixed to the world.
    std::string seg = "world", cur = l.name;
    for (;;) {
      if (cur == fa || cur == ua) {
        seg = cur;
        break;
      }
      const models::JointSpec* up = nullptr;
      for (const models::JointSpec& j : arm.all_joints)
        if (j.child_link == cur) up = &j;
      if (!up) break;
      cur = up->parent_link;
    }
    const Eigen::Isometry3d X_WL = models::fk_link(arm, l.name, zero);
    const Eigen::Isometry3d X_WS =
        seg == ua ? X_WU : seg == fa ? X_WF : Eigen::Isometry3d::Identity();
    json j = pose_json(X_WS.inverse() * X_WL);
    j["segment"] = seg;
    links[l.name] = std::move(j);
  }
  const auto site = [&](const std::string& link, const char* distal_joint,
                        const models::NodeMount& m) {
    const models::JointSpec* distal = arm.find_joint(distal_joint);
    const Eigen::Vector3d p = distal->X_PJ.translation();
    const Eigen::Vector3d pos = p - m.proximal_offset_m * p.normalized() + m.offset_m;
    const Eigen::Vector3d& rpy = m.misalignment_rpy_rad;
    const Eigen::Quaterniond q_BS = Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
    return json{{"link", link}, {"p_m", vec_json(pos)}, {"q_BS_wxyz", quat_json(q_BS)}};
  };
  return json{{"available", true},
              {"urdf_path", urdf_path},
              {"urdf", urdf},
              {"root_link", arm.root_link},
              {"links", std::move(links)},
              {"shoulder_W_m", vec_json(X_WU.translation())},
              {"elbow_U_m", vec_json((X_WU.inverse() * X_WF).translation())},
              {"sites",
               {{"upper_arm", site(ua, "elbow_flexion", upper)},
                {"forearm", site(fa, std::string(models::kWristJoint).c_str(), fore)}}}};
}

}  // namespace armtwin::experiments::twin::web_json
