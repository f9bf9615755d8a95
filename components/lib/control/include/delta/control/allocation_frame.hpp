#pragma once
// The CoG frame in which the ground allocator writes its allocation: the *measured* attitude with
// its heading removed, so that gravity and the ground normal are the frame's z and the contact
// point is where the frames really touch. A frame built from the commanded roll/pitch instead
// tilts gravity by the tracking lag, and during the stand-up that mis-states the gravity moment
// about the contact by m g r (cos roll - cos roll_des) (1.6 N m at 0.37 rad lag), more than the
// attitude feedback can make up.
// The frame is built from the rotation matrix, not from Euler angles: a rolling wheel passes the
// roll-pitch-yaw singularity (baselink x vertical) every half turn. The heading removed is the
// commanded yaw, which keeps the frame continuous.
// Lying flat (the link plane within flat_rad of horizontal) the frames touch the ground along a
// whole face and the lowest point is undefined; the robot then pivots on the edge it is commanded
// to roll toward: the sign of the commanded roll, else of the commanded roll rate, else + (the
// stand-up goes to +pi/2), and the frame is that of the roll +-flat_rad.
#include <Eigen/Core>

namespace delta::control {

// The baselink roll used lying flat (|measured| < flat_rad), else the measured roll.
double PivotRoll(double measured_roll_rad, double commanded_roll_rad, double commanded_rate_radps,
                 double flat_rad = 0.02);

// The link plane's tilt from horizontal (0 lying face down, pi/2 standing), Euler-free: the
// vertical component of the plane normal (baselink z), which rolling leaves unchanged.
double PlaneTilt(const Eigen::Matrix3d& R_WB);

// R_CB of the allocation frame for the measured baselink attitude R_WB.
Eigen::Matrix3d AllocationFrame(const Eigen::Matrix3d& R_WB, double commanded_yaw_rad, double commanded_roll_rad,
                                double commanded_rate_radps, double flat_rad = 0.02);

}  // namespace delta::control
