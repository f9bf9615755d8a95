#pragma once
// The shape a robot state carries (joint and vectoring angles), checked against the robot
// description, for the components that compute the model from the estimator's state.
#include <string>

#include <Eigen/Core>

#include "delta/model/robot_description.hpp"
#include "delta/msg/messages.hpp"

namespace delta::components {

// Fills q and phi; returns why the state cannot be used (empty when it can).
inline std::string ShapeFromState(const model::RobotDescription& d, const msg::RobotState& s, Eigen::VectorXd& q,
                                  Eigen::VectorXd& phi) {
  if (!s.valid) return std::string("robot state not valid: ") + s.health_reason;
  const int n = d.link_count();
  if (s.joint_count != d.joint_count() || s.gimbal_count != n) {
    return "robot state has " + std::to_string(s.joint_count) + " joints and " + std::to_string(s.gimbal_count) +
           " gimbals, the description " + std::to_string(d.joint_count()) + " and " + std::to_string(n);
  }
  q = Eigen::Map<const Eigen::VectorXd>(s.joint_angle_rad, d.joint_count());
  phi = Eigen::Map<const Eigen::VectorXd>(s.gimbal_angle_rad, n);
  return "";
}

}  // namespace delta::components
