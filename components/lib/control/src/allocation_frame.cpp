#include "delta/control/allocation_frame.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "delta/model/kinematics.hpp"

namespace delta::control {

double PivotRoll(double measured_roll_rad, double commanded_roll_rad, double commanded_rate_radps, double flat_rad) {
  if (std::abs(measured_roll_rad) >= flat_rad) return measured_roll_rad;
  double side = 1.0;
  if (std::abs(commanded_roll_rad) >= flat_rad) {
    side = std::copysign(1.0, commanded_roll_rad);
  } else if (commanded_rate_radps != 0.0) {
    side = std::copysign(1.0, commanded_rate_radps);
  }
  return side * flat_rad;
}

double PlaneTilt(const Eigen::Matrix3d& R_WB) { return std::acos(std::clamp(R_WB(2, 2), -1.0, 1.0)); }

Eigen::Matrix3d AllocationFrame(const Eigen::Matrix3d& R_WB, double commanded_yaw_rad, double commanded_roll_rad,
                                double commanded_rate_radps, double flat_rad) {
  // R_WB(2,2) is the vertical component of the link-plane normal: +-1 lying flat.
  if (std::abs(R_WB(2, 2)) < std::cos(flat_rad))
    return Eigen::AngleAxisd(-commanded_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_WB;
  // Flat: the baselink x axis is horizontal, far from the Euler singularity.
  const Eigen::Vector3d rpy = model::RpyFromRotation(R_WB);
  return model::RotationFromRpy(PivotRoll(rpy.x(), commanded_roll_rad, commanded_rate_radps, flat_rad), rpy.y(), 0.0);
}

}  // namespace delta::control
