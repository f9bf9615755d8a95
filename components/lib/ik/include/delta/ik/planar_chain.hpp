#pragma once
// The links of DELTA in their own plane: every joint axis is parallel (z of the link frames), so
// the chain is planar and its forward kinematics are 2-D rotations. The whole-body IK on the
// ground works in the vertical plane the links stand in. Built from the robot description (one
// home for the geometry); cross-checked against model::ComputeKinematics in the tests.
//
// Plane coordinates are the baselink frame's (x, y): link i's origin is its joint towards the
// baselink side (link 1's origin is its free tip), x along the link. Angles are CCW from the
// baselink's x axis.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "delta/model/robot_description.hpp"

namespace delta::ik {

struct PlanarLink {
  double length_m = 0.0;
  Eigen::Vector2d arc_centre_L = Eigen::Vector2d::Zero();  // in the link's (x, y)
  double arc_radius_m = 0.0;
  double arc_start_rad = 0.0, arc_end_rad = 0.0;          // ArcSpec convention (rotated by pi about z)
  Eigen::Vector2d guard_end_L = Eigen::Vector2d::Zero();  // model::EndEffectorL: the guard arc's far end
};

// Poses of the links in the baselink plane for joint angles q.
inline constexpr int kMaxLinks = 8;  // the paper's Appendix A goes to 7
// Fixed-capacity vectors and matrices (no heap in the IK's inner loop): variables [psi, q] (at
// most kMaxLinks), rows of the step (2 + one per link), clearances (one per link).
using VarVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 + kMaxLinks, 1>;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 + kMaxLinks, kMaxLinks>;

// Which point of an end link is its end effector: the link's free end, or the far end of its
// guard arc, which lies beyond the free end (8 cm further out and 5 cm to the outside on DELTA)
// and is what meets a button or a handle first when the link reaches forward.
enum class EePoint { kFreeEnd, kGuardEnd };

struct PlanarPose {
  std::array<Eigen::Vector2d, kMaxLinks> origin;  // link origins
  std::array<double, kMaxLinks> angle_rad;        // link x axes
};

class PlanarChain {
 public:
  explicit PlanarChain(const model::RobotDescription& d);

  int link_count() const { return static_cast<int>(links_.size()); }
  int joint_count() const { return link_count() - 1; }
  int baselink() const { return baselink_; }
  const PlanarLink& link(int i) const { return links_[static_cast<size_t>(i)]; }

  // Fills `pose` for joint angles q (size joint_count()).
  void Pose(const Eigen::Ref<const Eigen::VectorXd>& q, PlanarPose& pose) const;
  // A point given in link i's (x, y), in the baselink plane.
  static Eigen::Vector2d InPlane(const PlanarPose& pose, int link, const Eigen::Vector2d& p_L);
  // Link i's far end: its tip for the first link (its origin), the end of the last link.
  Eigen::Vector2d FreeEnd(const PlanarPose& pose, int link) const;
  // The end-effector point `which` of end link `link`, in that link's (x, y).
  Eigen::Vector2d EePointL(int link, EePoint which) const;
  // Angle of link i's arc (ArcSpec convention) whose point lies in direction `dir` (plane, unit)
  // from the arc's centre: the contact angle when `dir` points down.
  double ArcAngleTowards(const PlanarPose& pose, int link, const Eigen::Vector2d& dir) const;

 private:
  std::vector<PlanarLink> links_;
  int baselink_ = 0;
};

// 2-D rotation by `a` and the CCW perpendicular (x, y) -> (-y, x).
Eigen::Matrix2d Rot2(double a);
inline Eigen::Vector2d Perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }

}  // namespace delta::ik
