#pragma once
// MuJoCo model generated from the robot description at start-up (no hand-written MJCF that can
// drift from the model): a free-floating chain rooted at the baselink, in-plane joint hinges with
// position servos pressing against their limits, vectoring gimbal hinges, one thrust-plus-drag
// actuator per rotor on its tilted site, convex-mesh contact arcs, IMU site, ground plane.
#include <string>

#include "delta/model/robot_description.hpp"

namespace delta::sim {

struct MjcfOptions {
  double timestep_s = 0.001;
  double ground_friction = 1.0;
  int arc_facets = 128;
  // Width of the contact arc across the link plane (its radial depth is the description's). The
  // width is kept small (the original guard is a thin arc): a wide rim lets the standing robot
  // rest statically on its edge up to atan(width / 2 r) of lean (2.8 deg at 4 cm), which hides
  // the balance controller's errors and is not what the model's line contact describes.
  double arc_width_m = 0.01;
  double initial_height_m = 0.6;  // baselink origin above the ground
  // MuJoCo's noslip post-solver (0: off, as the flight and ground missions were tuned): its soft
  // friction otherwise lets a squeezed object creep in a steady grip.
  int noslip_iterations = 0;
  // Scenario hook: MJCF elements inserted into <worldbody> (objects such as a button, a slide
  // door, a box or a ladder), and into <asset>.
  std::string extra_worldbody_xml;
  std::string extra_asset_xml;
  std::string extra_equality_xml;  // inside <equality> (a box's hand)
};

std::string BuildMjcf(const model::RobotDescription& d, const MjcfOptions& o = {});

// Names used in the generated model.
std::string LinkBodyName(int link);
std::string JointName(int joint);
std::string GimbalJointName(int link);
std::string RotorSiteName(int link);
inline constexpr const char* kImuSite = "imu";

}  // namespace delta::sim
