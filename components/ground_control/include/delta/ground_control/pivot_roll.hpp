#pragma once
// The baselink roll at which the ground allocator evaluates the shape's kinematics and contact.
// The allocation is written in the CoG frame of the *measured* roll/pitch, so that gravity and
// the ground normal are the frame's z and the contact point is where the frames really touch:
// a frame built from the commanded roll instead tilts gravity by the tracking lag, and during the
// stand-up that mis-states the gravity moment about the contact by m g r (cos roll - cos roll_des)
// (1.6 N m at 0.37 rad lag), more than the attitude feedback can make up.
// Lying flat (|roll| < flat_rad) the frames touch the ground along a whole face and the lowest
// point is undefined; the robot then pivots on the edge it is commanded to roll toward: the sign
// of the commanded roll, else of the commanded roll rate, else + (the stand-up goes to +pi/2).
namespace delta::ground {

double PivotRoll(double measured_roll_rad, double commanded_roll_rad, double commanded_rate_radps, double flat_rad = 0.02);

}  // namespace delta::ground
