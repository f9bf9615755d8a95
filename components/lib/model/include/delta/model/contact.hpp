#pragma once
// The ground contact point {c0}: the lowest point of the contact arcs in the gravity-aligned
// CoG frame, computed in closed form per arc (the extremum of a sinusoid over the arc's span).
#include <Eigen/Core>

#include "delta/model/kinematics.hpp"

namespace delta::model {

struct ContactPoint {
  bool valid = false;
  int link = -1;                                  // 0-based link whose arc is lowest
  double arc_angle_rad = 0.0;                     // position on that arc (ArcSpec convention)
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();  // in the CoG frame
  bool degenerate = false;                        // the arc plane is horizontal: every point is equally low
};

ContactPoint ComputeContactPoint(const RobotDescription& d, const Kinematics& k);

// Point of `link`'s arc at `angle` in the CoG frame.
Eigen::Vector3d ArcPoint(const RobotDescription& d, const Kinematics& k, int link, double angle);

}  // namespace delta::model
