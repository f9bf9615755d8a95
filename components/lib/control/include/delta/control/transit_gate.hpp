#pragma once
// A rotor's thrust while its gimbal is still turning to the commanded angle. The allocation
// assumes each thrust acts along its commanded direction at once; the gimbal needs time to get
// there (12.5 rad/s on DELTA: a quarter of a second for a half turn), and meanwhile the full
// thrust would push along the direction the gimbal still has. In MANIPULATION, where the widened
// range lets the allocation swing a loaded rotor to the far side of its gimbal in one tick, that
// push tipped the reaching robot (door_open: rotor 2 commanded from 1.53 to 4.66 rad at 11 N).
#include <Eigen/Core>

namespace delta::control {

// The share of the allocated thrust sent while the gimbal is `error` (rad, any winding) from the
// commanded angle: cos(error)^sharpness where it is positive, else 0. Sharpness 10: 95 % within
// 0.1 rad, half at 0.37 rad, under 1 % beyond 1.1 rad. 0: always 1 (no gate).
double TransitShare(double error_rad, double sharpness);

// Scales `thrust_N` in place by each rotor's share; returns the rotors gated below 95 % (bit i).
unsigned GateThrustInTransit(const Eigen::VectorXd& commanded_rad, const Eigen::VectorXd& measured_rad,
                             double sharpness, Eigen::VectorXd& thrust_N);

}  // namespace delta::control
