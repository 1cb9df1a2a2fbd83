// What the URDF reader (models/arm_model.cpp, parse_arm_urdf) must do with any text, as one
// function shared by the libFuzzer target (clang, sanitizers) and the corpus replay in the normal
// suite (g++): either throw ModelError naming the source ("SOURCE: ..." or "SOURCE:LINE: ..."), or
// return a model within the physical bounds arm_model.hpp documents. The input is the URDF text
// itself.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <typeinfo>

#include <Eigen/Eigenvalues>

#include "models/arm_model.hpp"
#include "tests/support/fuzz_contract.hpp"

namespace armtwin::models::fuzz {

inline const std::string kSource = "fuzz.urdf";

// "" when every number of the model is finite and the segments and joints are what the header
// documents; else the first problem.
inline std::string check_model(const ArmModel& arm) {
  if (arm.joints.size() != kArmJointNames.size()) return "not five required joints";
  for (std::size_t i = 0; i < arm.joints.size(); ++i) {
    const JointSpec& j = arm.joints[i];
    if (j.name != kArmJointNames[i]) return "required joint " + std::to_string(i) + " is " + j.name;
    if (j.type == JointType::kFixed) return "required joint " + j.name + " is fixed";
    if (std::isnan(j.lower_rad) || std::isnan(j.upper_rad) || !(j.lower_rad <= j.upper_rad))
      return "joint " + j.name + ": limits not ordered";
  }
  for (const JointSpec& j : arm.all_joints) {
    if (!j.X_PJ.matrix().allFinite()) return "joint " + j.name + ": origin not finite";
    if (j.X_PJ.translation().norm() > std::sqrt(3.0) * kMaxOrigin_m)
      return "joint " + j.name + ": origin farther than kMaxOrigin_m per axis";
    if (j.type == JointType::kRevolute &&
        (std::abs(j.lower_rad) > kMaxJointLimit_rad || std::abs(j.upper_rad) > kMaxJointLimit_rad))
      return "joint " + j.name + ": limit beyond kMaxJointLimit_rad";
    const Eigen::Matrix3d RtR = j.X_PJ.linear().transpose() * j.X_PJ.linear();
    if (!RtR.isApprox(Eigen::Matrix3d::Identity(), 1e-6))
      return "joint " + j.name + ": origin rotation not orthonormal";
    if (j.type != JointType::kFixed &&
        (!j.axis_J.allFinite() || std::abs(j.axis_J.norm() - 1.0) > 1e-9))
      return "joint " + j.name + ": axis not a unit vector";
  }
  for (const LinkSpec& l : arm.links) {
    if (!std::isfinite(l.mass_kg) || !l.X_LC.matrix().allFinite() || !l.inertia_C_kgm2.allFinite())
      return "link " + l.name + ": mass properties not finite";
    if (l.has_inertial() && !(l.mass_kg >= kMinLinkMass_kg && l.mass_kg <= kMaxLinkMass_kg))
      return "link " + l.name + ": mass outside [kMinLinkMass_kg, kMaxLinkMass_kg]";
    if (l.has_inertial() && l.X_LC.translation().norm() > std::sqrt(3.0) * kMaxOrigin_m)
      return "link " + l.name + ": centre of mass farther than kMaxOrigin_m per axis";
    if (l.has_inertial()) {
      // Positive definite: a body's inertia about its centre of mass.
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(l.inertia_C_kgm2);
      if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0))
        return "link " + l.name + ": inertia not positive definite";
    }
  }
  for (const SegmentSpec* s : {&arm.upper_arm, &arm.forearm}) {
    if (!(std::isfinite(s->length_m) && s->length_m > 0.05))
      return "segment " + s->link + ": length not finite and above 5 cm";
    if (!(std::isfinite(s->mass_kg) && s->mass_kg > 0.0))
      return "segment " + s->link + ": mass not finite and positive";
    if (!s->com_m.allFinite() || !s->inertia_kgm2.allFinite())
      return "segment " + s->link + ": COM or inertia not finite";
  }
  return {};
}

// Runs one input through parse_arm_urdf. Returns "" if it kept its contract, else what broke.
inline std::string check_urdf(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return test::reader_contract<ModelError>(
      "ModelError", "", [&] { return parse_arm_urdf(text, kSource); },
      [](const ModelError& e) -> std::string {
        if (std::string(e.what()).rfind(kSource + ":", 0) != 0)
          return std::string("ModelError not naming the source: ") + e.what();
        return {};
      },
      check_model);
}

}  // namespace armtwin::models::fuzz
