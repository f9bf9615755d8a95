#include "delta/ik/planar_chain.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "delta/model/end_effector.hpp"

namespace delta::ik {

Eigen::Matrix2d Rot2(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

PlanarChain::PlanarChain(const model::RobotDescription& d) : baselink_(d.baselink) {
  if (d.link_count() > kMaxLinks)
    throw std::invalid_argument("PlanarChain: " + std::to_string(d.link_count()) + " links, at most " +
                                std::to_string(kMaxLinks));
  for (const auto& l : d.links) {
    PlanarLink p;
    p.length_m = l.length_m;
    p.arc_centre_L = l.arc.center_m;
    p.arc_radius_m = l.arc.radius_m;
    p.arc_start_rad = l.arc.start_rad;
    p.arc_end_rad = l.arc.end_rad;
    p.guard_end_L = model::EndEffectorL(d, static_cast<int>(links_.size())).head<2>();
    links_.push_back(p);
  }
}

void PlanarChain::Pose(const Eigen::Ref<const Eigen::VectorXd>& q, PlanarPose& pose) const {
  if (q.size() != joint_count())
    throw std::invalid_argument("PlanarChain::Pose: expected " + std::to_string(joint_count()) + " joint angles, got " +
                                std::to_string(q.size()));
  const size_t n = links_.size(), b = static_cast<size_t>(baselink_);
  pose.origin[b].setZero();
  pose.angle_rad[b] = 0.0;
  // As model::ComputeKinematics: X_{i+1} = X_i Trans(length_i, 0, 0) Rz(q_i).
  for (size_t i = b; i + 1 < n; ++i) {
    pose.origin[i + 1] = pose.origin[i] + Rot2(pose.angle_rad[i]) * Eigen::Vector2d(links_[i].length_m, 0);
    pose.angle_rad[i + 1] = pose.angle_rad[i] + q[static_cast<Eigen::Index>(i)];
  }
  for (size_t i = b; i > 0; --i) {
    pose.angle_rad[i - 1] = pose.angle_rad[i] - q[static_cast<Eigen::Index>(i - 1)];
    pose.origin[i - 1] = pose.origin[i] - Rot2(pose.angle_rad[i - 1]) * Eigen::Vector2d(links_[i - 1].length_m, 0);
  }
}

Eigen::Vector2d PlanarChain::InPlane(const PlanarPose& pose, int link, const Eigen::Vector2d& p_L) {
  const size_t s = static_cast<size_t>(link);
  return pose.origin[s] + Rot2(pose.angle_rad[s]) * p_L;
}

Eigen::Vector2d PlanarChain::FreeEnd(const PlanarPose& pose, int link) const {
  if (link == 0) return pose.origin[0];
  return InPlane(pose, link, Eigen::Vector2d(links_[static_cast<size_t>(link)].length_m, 0));
}

Eigen::Vector2d PlanarChain::EePointL(int link, EePoint which) const {
  const PlanarLink& l = links_[static_cast<size_t>(link)];
  // Link 1's free end is its origin (its joint at x = length), the last link's at x = length.
  return which == EePoint::kFreeEnd ? Eigen::Vector2d(link == 0 ? 0.0 : l.length_m, 0.0) : l.guard_end_L;
}

double PlanarChain::ArcAngleTowards(const PlanarPose& pose, int link, const Eigen::Vector2d& dir) const {
  // Arc point at angle a: centre + R_link (-cos a, -sin a) (the ArcSpec frame is turned by pi).
  const Eigen::Vector2d d_L = Rot2(-pose.angle_rad[static_cast<size_t>(link)]) * dir;
  return std::atan2(-d_L.y(), -d_L.x());
}

}  // namespace delta::ik
