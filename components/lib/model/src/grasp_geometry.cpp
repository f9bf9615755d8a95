#include "delta/model/grasp_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "delta/model/joint_torque.hpp"

namespace delta::model {

namespace {

// The inner corner of `link`'s frame band at `angle`: the frame's solid is the band between
// its inner and outer radius, and at a free end the inner corner stands out furthest towards
// the other end link (the outer one lies 3 cm further out and round: a box centred between the
// outer corners hung 3 cm off the line of its contacts and turned in the grip).
Eigen::Vector3d InnerCorner(const RobotDescription& d, const Kinematics& k, int link, double angle) {
  const auto& arc = d.links[static_cast<size_t>(link)].arc;
  const double r = arc.radius_m - arc.depth_m;
  const Eigen::Vector3d p_L(arc.center_m.x() - r * std::cos(angle), arc.center_m.y() - r * std::sin(angle), 0.0);
  return k.R_CL[static_cast<size_t>(link)] * p_L + k.p_CL_C[static_cast<size_t>(link)];
}

}  // namespace

Eigen::Vector3d FirstGraspFace(const RobotDescription& d, const Kinematics& k) {
  return InnerCorner(d, k, 0, d.links.front().arc.start_rad);
}

Eigen::Vector3d LastGraspFace(const RobotDescription& d, const Kinematics& k) {
  return InnerCorner(d, k, d.link_count() - 1, d.links.back().arc.end_rad);
}

Eigen::Vector3d GraspCentre(const RobotDescription& d, const Kinematics& k) {
  return 0.5 * (FirstGraspFace(d, k) + LastGraspFace(d, k));
}

void AttachPointMass(Kinematics& k, double mass_kg, const Eigen::Vector3d& p_C) {
  if (mass_kg <= 0.0) return;
  const double total = k.mass_kg + mass_kg;
  const Eigen::Vector3d shift = mass_kg * p_C / total;  // the new CoG in the old CoG frame
  auto parallel = [](double m, const Eigen::Vector3d& r) {
    return Eigen::Matrix3d(m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
  };
  k.I_C += parallel(k.mass_kg, -shift) + parallel(mass_kg, p_C - shift);
  for (auto* points : {&k.p_CL_C, &k.p_CRotor_C, &k.p_CBodyCom_C})
    for (auto& p : *points) p -= shift;
  k.p_CBodyCom_C.push_back(p_C - shift);
  k.body_mass_kg.push_back(mass_kg);
  k.body_link.push_back(0);
  k.p_BCo_B += k.R_CB.transpose() * shift;
  k.mass_kg = total;
}

Eigen::VectorXd SqueezeTorquePerNewton(const RobotDescription& d, const Kinematics& k) {
  const Eigen::Vector3d c1 = FirstGraspFace(d, k), c2 = LastGraspFace(d, k);
  const Eigen::Vector3d e = (c2 - c1).normalized();
  return (PointJacobian(d, k, 0, c1).transpose() * (-e) + PointJacobian(d, k, d.link_count() - 1, c2).transpose() * e)
      .cwiseAbs();
}

double EndLinkGap(const RobotDescription& d, const Eigen::VectorXd& q) {
  Kinematics k(d);
  ComputeKinematics(d, k, q, Eigen::VectorXd::Zero(d.link_count()));
  return (LastGraspFace(d, k) - FirstGraspFace(d, k)).norm();
}

std::optional<Eigen::VectorXd> EqualJointsForGap(const RobotDescription& d, double gap_m, std::string* why) {
  const int n = d.joint_count();
  auto gap_at = [&](double q) { return EndLinkGap(d, Eigen::VectorXd::Constant(n, q)); };
  // From straight (0) to the upper limit, folding the joints inward brings the end links together
  // (the standard shape closes the triangle): there the gap falls monotonically. Negative angles
  // fold the links the other way, away from a grasp.
  double lo = std::max(0.0, d.joint.lower_rad), hi = d.joint.upper_rad;
  const double widest = gap_at(lo), narrowest = gap_at(hi);
  if (!std::isfinite(gap_m) || gap_m > widest || gap_m < narrowest || widest <= narrowest) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "a gap of %.3f m between the end links is out of reach (%.3f to %.3f m with equal joints)", gap_m,
                  narrowest, widest);
    *why = b;
    return std::nullopt;
  }
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (gap_at(mid) > gap_m ? lo : hi) = mid;
  }
  return Eigen::VectorXd::Constant(n, 0.5 * (lo + hi));
}

}  // namespace delta::model
