#pragma once
// The robot the tests use: config/robot_delta.yaml, loaded once per test binary, and the shapes
// the tests name (joint angles and vectoring angles of the three-link robot).
#include <Eigen/Core>

#include "delta/model/robot_description.hpp"
#include "test_domain.hpp"

namespace delta::testing {

inline const model::RobotDescription& DeltaRobot() {
  static const model::RobotDescription d = model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml");
  return d;
}

struct Shape {
  Eigen::VectorXd q;    // joint angles, rad
  Eigen::VectorXd phi;  // vectoring angles, rad
};

// The description's standard flight shape (the equilateral triangle), vectoring at zero.
inline Shape StandardShape(const model::RobotDescription& d = DeltaRobot()) {
  return {d.standard_joint_angles_rad, Eigen::VectorXd::Zero(d.link_count())};
}

// All joints at zero (the links in a line), vectoring at zero.
inline Shape StraightShape(const model::RobotDescription& d = DeltaRobot()) {
  return {Eigen::VectorXd::Zero(d.joint_count()), Eigen::VectorXd::Zero(d.link_count())};
}

}  // namespace delta::testing
