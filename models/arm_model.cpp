#include "models/arm_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

namespace armtwin::models {
namespace {

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw ModelError(source + ": " + what);
}

// "FILE:LINE: " (or "FILE: " when the line is not known).
std::string where(const std::string& source, int line) {
  return line > 0 ? source + ":" + std::to_string(line) + ": " : source + ": ";
}

std::string num_text(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// The URDF's elements as the XML text has them, for lines and for the numbers' own text (urdfdom
// reports neither, and drops an <inertial> it cannot read instead of failing).
struct UrdfText {
  TiXmlDocument doc;
  std::map<std::string, const TiXmlElement*> links, joints;
  const TiXmlElement* link(const std::string& name) const {
    const auto it = links.find(name);
    return it == links.end() ? nullptr : it->second;
  }
  const TiXmlElement* joint(const std::string& name) const {
    const auto it = joints.find(name);
    return it == joints.end() ? nullptr : it->second;
  }
};

// The element's first child `tag`, or null.
const TiXmlElement* child(const TiXmlElement* e, const char* tag) {
  return e ? e->FirstChildElement(tag) : nullptr;
}

int line_of(const TiXmlElement* e) { return e ? e->Row() : 0; }

// Every number attribute urdfdom reads inside <link>/<inertial> and <joint>: finite numbers, as
// many as the attribute takes. Checked on the text, so the error names the line and the value.
void check_numbers(const std::string& source, const std::string& owner, const TiXmlElement* e) {
  struct Attr {
    const char* tag;
    const char* name;
    int count;
  };
  static constexpr Attr kAttrs[] = {
      {"origin", "xyz", 3},           {"origin", "rpy", 3},
      {"axis", "xyz", 3},             {"mass", "value", 1},
      {"inertia", "ixx", 1},          {"inertia", "ixy", 1},
      {"inertia", "ixz", 1},          {"inertia", "iyy", 1},
      {"inertia", "iyz", 1},          {"inertia", "izz", 1},
      {"limit", "lower", 1},          {"limit", "upper", 1},
      {"limit", "effort", 1},         {"limit", "velocity", 1},
      {"dynamics", "damping", 1},     {"dynamics", "friction", 1},
      {"mimic", "multiplier", 1},     {"mimic", "offset", 1},
      {"calibration", "rising", 1},   {"calibration", "falling", 1},
      {"safety_controller", "soft_lower_limit", 1},
      {"safety_controller", "soft_upper_limit", 1},
      {"safety_controller", "k_position", 1},
      {"safety_controller", "k_velocity", 1}};
  for (const Attr& a : kAttrs) {
    if (std::string(e->Value()) != a.tag) continue;
    const char* text = e->Attribute(a.name);
    if (!text) continue;
    const std::string at = where(source, e->Row()) + owner + ": <" + a.tag + " " + a.name +
                           "=\"" + text + "\">: ";
    std::istringstream words{std::string(text)};
    std::string w;
    int n = 0;
    while (words >> w) {
      ++n;
      const char* b = w.data() + (w[0] == '+' ? 1 : 0);
      double v = 0.0;
      const auto [p, ec] = std::from_chars(b, w.data() + w.size(), v);
      if (ec == std::errc::result_out_of_range) throw ModelError(at + "'" + w + "' is out of range");
      if (ec != std::errc() || p != w.data() + w.size())
        throw ModelError(at + "'" + w + "' is not a number");
      if (!std::isfinite(v)) throw ModelError(at + "values must be finite numbers");
    }
    if (n != a.count)
      throw ModelError(at + "expected " + std::to_string(a.count) + " number" +
                       (a.count > 1 ? "s" : "") + ", found " + std::to_string(n));
  }
}

// Walks `e`'s descendants, checking numbers (visual and collision geometry is not read).
void check_numbers_below(const std::string& source, const std::string& owner,
                         const TiXmlElement* e) {
  for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string tag = c->Value();
    if (tag == "visual" || tag == "collision") continue;
    check_numbers(source, owner, c);
    check_numbers_below(source, owner, c);
  }
}

// Reads the XML, indexes the links and joints by name and checks their numbers.
void read_urdf_text(const std::string& xml, const std::string& source, UrdfText& t) {
  t.doc.Parse(xml.c_str());
  if (t.doc.Error())
    throw ModelError(where(source, t.doc.ErrorRow()) + "not well-formed XML: " + t.doc.ErrorDesc());
  const TiXmlElement* robot = t.doc.FirstChildElement("robot");
  if (!robot) throw ModelError(source + ": no <robot> element (not a URDF)");
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Value();
    if (tag != "link" && tag != "joint") continue;
    const char* name = e->Attribute("name");
    const std::string owner = tag + " '" + (name ? name : "") + "'";
    check_numbers_below(source, owner, e);
    if (name) (tag == "link" ? t.links : t.joints).emplace(name, e);
  }
}

// urdfdom reports through console_bridge, on stderr by default: its last error is kept for our
// message instead. The handler is process-wide, so parses are serialised.
class UrdfdomErrors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) last = text;
  }
  std::string last;
};

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, std::string& error) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  UrdfdomErrors errors;
  console_bridge::useOutputHandler(&errors);
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  error = errors.last;
  return urdf;
}

// The physical bounds of one link's <inertial> (arm_model.hpp); `e` is its <link> element.
void check_inertial(const std::string& source, const LinkSpec& l, const TiXmlElement* e) {
  const TiXmlElement* inertial = child(e, "inertial");
  const std::string owner = "link '" + l.name + "': ";
  auto at = [&](const char* tag) {
    const TiXmlElement* c = child(inertial, tag);
    return where(source, line_of(c ? c : inertial ? inertial : e)) + owner;
  };
  const double m = l.mass_kg;
  if (!(m >= kMinLinkMass_kg && m <= kMaxLinkMass_kg))
    throw ModelError(at("mass") + "mass " + num_text(m) + " kg: a link's mass must lie in [" +
                     num_text(kMinLinkMass_kg) + ", " + num_text(kMaxLinkMass_kg) +
                     "] kg (leave out <inertial> for a massless link)");
  const Eigen::Vector3d c = l.X_LC.translation();
  if (!(c.stableNorm() <= kMaxOrigin_m))
    throw ModelError(at("origin") + "centre of mass " + num_text(c.stableNorm()) +
                     " m from the link frame (at most " + num_text(kMaxOrigin_m) + " m)");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(l.inertia_C_kgm2,
                                                           Eigen::EigenvaluesOnly);
  const Eigen::Vector3d I = eig.eigenvalues();  // ascending
  const std::string moments =
      " (principal moments " + num_text(I[0]) + ", " + num_text(I[1]) + ", " + num_text(I[2]) +
      " kg m^2)";
  if (!(I[0] > 0.0))
    throw ModelError(at("inertia") + "the inertia is not positive definite" + moments);
  // A rigid body's principal moments obey A + B >= C (equal for a flat plate).
  if (I[0] + I[1] < I[2] * (1.0 - 1e-12))
    throw ModelError(at("inertia") +
                     "the principal moments break the triangle inequality A + B >= C" + moments);
  const double r_min = std::sqrt(I[0] / m), r_max = std::sqrt(I[2] / m);
  if (r_min < kMinGyration_m || r_max > kMaxGyration_m)
    throw ModelError(at("inertia") + "radii of gyration " + num_text(r_min) + " to " +
                     num_text(r_max) + " m for " + num_text(m) + " kg: each must lie in [" +
                     num_text(kMinGyration_m) + ", " + num_text(kMaxGyration_m) + "] m" + moments);
}

// A joint's origin and limits (arm_model.hpp); `e` is its <joint> element.
void check_joint(const std::string& source, const JointSpec& j, const TiXmlElement* e) {
  const std::string owner = "joint '" + j.name + "': ";
  const TiXmlElement* origin = child(e, "origin");
  const double d = j.X_PJ.translation().stableNorm();
  if (!(d <= kMaxOrigin_m))
    throw ModelError(where(source, line_of(origin ? origin : e)) + owner + "origin " +
                     num_text(d) + " m from the parent link frame (at most " +
                     num_text(kMaxOrigin_m) + " m)");
  if (j.type == JointType::kRevolute &&
      !(std::abs(j.lower_rad) <= kMaxJointLimit_rad && std::abs(j.upper_rad) <= kMaxJointLimit_rad)) {
    const TiXmlElement* limit = child(e, "limit");
    throw ModelError(where(source, line_of(limit ? limit : e)) + owner + "limits [" +
                     num_text(j.lower_rad) + ", " + num_text(j.upper_rad) +
                     "] rad: a revolute joint's limits lie within +-2 pi (one turn either way); "
                     "use a continuous joint for more");
  }
}

// TinyXML 2.6 (urdfdom's parser too) steps over a UTF-8 sequence by the length its first byte
// announces, so a sequence cut short at the end makes it read past the text. The offset of the
// first byte that is not part of a complete UTF-8 sequence (or is NUL), or npos.
std::size_t first_non_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c == 0                   ? 0
                          : c < 0x80               ? 1
                          : c >= 0xC2 && c <= 0xDF ? 2
                          : c >= 0xE0 && c <= 0xEF ? 3
                          : c >= 0xF0 && c <= 0xF4 ? 4
                                                   : 0;
    if (n == 0 || n > s.size() - i) return i;
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return i;
    i += n;
  }
  return std::string::npos;
}

}  // namespace

const JointSpec* ArmModel::find_joint(std::string_view name) const {
  for (const auto& j : all_joints)
    if (j.name == name) return &j;
  return nullptr;
}

const LinkSpec* ArmModel::find_link(std::string_view name) const {
  for (const auto& l : links)
    if (l.name == name) return &l;
  return nullptr;
}

int ArmModel::joint_index(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

ArmModel parse_arm_urdf(const std::string& urdf_xml, const std::string& source) {
  if (const std::size_t at = first_non_utf8(urdf_xml); at != std::string::npos) {
    const auto end = urdf_xml.begin() + static_cast<std::ptrdiff_t>(at);
    const int line = 1 + static_cast<int>(std::count(urdf_xml.begin(), end, '\n'));
    throw ModelError(where(source, line) + "byte " + std::to_string(at) +
                     " is not UTF-8 text (a URDF is XML in UTF-8)");
  }
  UrdfText text;
  read_urdf_text(urdf_xml, source, text);
  std::string urdfdom_error;
  urdf::ModelInterfaceSharedPtr urdf = parse_with_urdfdom(urdf_xml, urdfdom_error);
  if (!urdf)
    fail(source, "not a valid URDF (urdfdom: " +
                     (urdfdom_error.empty() ? std::string("could not parse it") : urdfdom_error) +
                     ")");
  auto root = urdf->getRoot();
  if (!root) fail(source, "URDF has no root link");

  ArmModel arm;
  arm.source_path = source;
  arm.root_link = root->name;
  auto link_at = [&](const std::string& name) {
    return where(source, line_of(text.link(name))) + "link '" + name + "': ";
  };
  auto joint_at = [&](const std::string& name) {
    return where(source, line_of(text.joint(name))) + "joint '" + name + "': ";
  };

  // Depth-first over the tree so that all_joints is in chain order (parents before children).
  std::vector<urdf::LinkConstSharedPtr> stack{root};
  // urdfdom accepts a joint whose child is its parent. By name, not address (urdfdom's names
  // are unique): the set's work then does not depend on where the heap put the links.
  std::set<std::string> visited;
  while (!stack.empty()) {
    auto link = stack.back();
    stack.pop_back();
    if (!visited.insert(link->name).second)
      throw ModelError(link_at(link->name) + "reached twice from the root (a joint loop)");
    LinkSpec ls;
    ls.name = link->name;
    const TiXmlElement* le = text.link(ls.name);
    ls.line = line_of(le);
    if (link->inertial) {
      ls.mass_kg = link->inertial->mass;
      ls.X_LC = to_iso(link->inertial->origin);
      const auto& in = *link->inertial;
      ls.inertia_C_kgm2 << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      check_inertial(source, ls, le);
    } else if (const TiXmlElement* inertial = child(le, "inertial")) {
      // urdfdom drops an <inertial> it cannot read and goes on: the link would turn massless.
      throw ModelError(where(source, line_of(inertial)) + "link '" + ls.name +
                       "': its <inertial> could not be read" +
                       (urdfdom_error.empty() ? std::string() : " (urdfdom: " + urdfdom_error + ")"));
    }
    arm.links.push_back(ls);
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
      const urdf::Joint& j = **it;
      JointSpec js;
      js.name = j.name;
      js.line = line_of(text.joint(j.name));
      js.parent_link = j.parent_link_name;
      js.child_link = j.child_link_name;
      js.X_PJ = to_iso(j.parent_to_joint_origin_transform);
      js.axis_J = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
      switch (j.type) {
        case urdf::Joint::REVOLUTE:
          js.type = JointType::kRevolute;
          if (!j.limits) throw ModelError(joint_at(j.name) + "revolute but has no <limit>");
          js.lower_rad = j.limits->lower;
          js.upper_rad = j.limits->upper;
          break;
        case urdf::Joint::CONTINUOUS:
          js.type = JointType::kContinuous;
          js.lower_rad = -std::numeric_limits<double>::infinity();
          js.upper_rad = std::numeric_limits<double>::infinity();
          break;
        case urdf::Joint::FIXED:
          js.type = JointType::kFixed;
          break;
        default:
          throw ModelError(joint_at(j.name) +
                           "unsupported type (only revolute, continuous, fixed)");
      }
      if (js.type != JointType::kFixed) {
        if (js.axis_J.norm() < 1e-9) throw ModelError(joint_at(j.name) + "zero axis");
        js.axis_J.normalize();
      }
      check_joint(source, js, text.joint(j.name));
      arm.all_joints.push_back(js);
    }
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it)
      stack.push_back(*it);
  }

  // The five required joints, each movable, in the documented order.
  for (std::string_view name : kArmJointNames) {
    const JointSpec* j = arm.find_joint(name);
    if (!j) fail(source, "missing required joint '" + std::string(name) + "'");
    if (j->type == JointType::kFixed)
      throw ModelError(joint_at(j->name) + "must be revolute or continuous, not fixed");
    if (j->type == JointType::kRevolute && !(j->lower_rad <= j->upper_rad))
      throw ModelError(joint_at(j->name) + "lower limit above upper limit");
    arm.joints.push_back(*j);
  }
  for (std::string_view name : {kUpperArmLink, kForearmLink}) {
    const LinkSpec* l = arm.find_link(name);
    if (!l) fail(source, "missing required link '" + std::string(name) + "'");
    if (!l->has_inertial()) throw ModelError(link_at(l->name) + "needs an <inertial> (a mass)");
  }
  if (arm.find_joint("shoulder_rotation")->child_link != kUpperArmLink)
    throw ModelError(joint_at("shoulder_rotation") + "must have child link 'upper_arm'");
  if (arm.find_joint("forearm_pronation")->child_link != kForearmLink)
    throw ModelError(joint_at("forearm_pronation") + "must have child link 'forearm'");
  const JointSpec* wrist = arm.find_joint(kWristJoint);
  if (!wrist) fail(source, "missing required joint 'wrist' (its origin marks the wrist centre)");
  if (wrist->parent_link != kForearmLink)
    throw ModelError(joint_at(wrist->name) + "must have parent link 'forearm'");

  // Segment summaries: lengths from the distal joints' origins.
  auto segment = [&](std::string_view link, const JointSpec& distal) {
    const LinkSpec* l = arm.find_link(link);
    SegmentSpec s;
    s.link = std::string(link);
    s.length_m = distal.X_PJ.translation().norm();
    s.mass_kg = l->mass_kg;
    s.com_m = l->X_LC.translation();
    s.inertia_kgm2 = l->X_LC.linear() * l->inertia_C_kgm2 * l->X_LC.linear().transpose();
    return s;
  };
  const JointSpec* elbow = arm.find_joint("elbow_flexion");
  if (elbow->parent_link != kUpperArmLink)
    throw ModelError(joint_at(elbow->name) + "must have parent link 'upper_arm'");
  arm.upper_arm = segment(kUpperArmLink, *elbow);
  arm.forearm = segment(kForearmLink, *wrist);
  for (const JointSpec* distal : {elbow, wrist})
    if (distal->X_PJ.translation().norm() <= 0.05)
      throw ModelError(joint_at(distal->name) +
                       "origin " + num_text(distal->X_PJ.translation().norm()) +
                       " m: the upper arm and the forearm must each be longer than 5 cm (elbow "
                       "and wrist origins)");
  return arm;
}

ArmModel load_arm_urdf(const std::string& path) {
  // A device or a pipe (/dev/zero, a FIFO) would be read without end: only regular files, and
  // no more than kMaxUrdfBytes of them.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ModelError(path + ": not a regular file (a URDF must be a file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open the URDF file");
  std::string text;
  char chunk[1 << 14];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxUrdfBytes)
      throw ModelError(path + ": larger than " + std::to_string(kMaxUrdfBytes) +
                       " bytes; the arm's URDF is a few kB");
  }
  if (in.bad()) throw ModelError(path + ": cannot read the URDF file");
  return parse_arm_urdf(text, path);
}

Eigen::Isometry3d fk_link(const ArmModel& arm, std::string_view link, std::span<const double> q) {
  if (q.size() != arm.joints.size())
    throw std::invalid_argument("fk_link: expected " + std::to_string(arm.joints.size()) +
                                " joint angles");
  // Walk from the link up to the root, then multiply root-to-link.
  std::vector<const JointSpec*> chain;
  std::string cur(link);
  if (!arm.find_link(cur)) throw std::invalid_argument("fk_link: no link '" + cur + "'");
  while (cur != arm.root_link) {
    const JointSpec* parent = nullptr;
    for (const auto& j : arm.all_joints)
      if (j.child_link == cur) parent = &j;
    if (!parent) throw std::invalid_argument("fk_link: link '" + cur + "' has no parent joint");
    chain.push_back(parent);
    cur = parent->parent_link;
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const JointSpec& j = **it;
    X = X * j.X_PJ;
    if (j.type != JointType::kFixed) {
      const int i = arm.joint_index(j.name);
      const double angle = i >= 0 ? q[i] : 0.0;  // movable joints outside the five stay at 0
      X = X * Eigen::AngleAxisd(angle, j.axis_J);
    }
  }
  return X;
}

}  // namespace armtwin::models
