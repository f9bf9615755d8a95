#pragma once
// The end effector of an end link: the far end of its guard arc (the frame's end beyond the
// link's free end: what meets a button, a handle or a tool first when the link reaches out), and
// the magnet the robot may carry there (robot.magnet.link).
#include <Eigen/Core>

#include "delta/model/kinematics.hpp"
#include "delta/model/robot_description.hpp"

namespace delta::model {

// The end effector of end link `link` (0-based) in that link's frame (z = 0: the links' plane).
Eigen::Vector3d EndEffectorL(const RobotDescription& d, int link);
// The magnet's point in the CoG frame of `k` (after ComputeKinematics); NaN without a magnet.
Eigen::Vector3d MagnetPointC(const RobotDescription& d, const Kinematics& k);

}  // namespace delta::model
