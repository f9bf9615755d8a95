#pragma once
// The robot description (config/robot_*.yaml): links, rotors, joints, vectoring, contact arcs,
// IMU pose. Loaded once, validated strictly; every consumer (model, allocators, simulator)
// builds from it.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace delta::model {

struct RigidBody {
  std::string name;
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();         // in the link frame
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about the CoM, link axes
};

struct RotorSpec {
  double x_m = 0.0;       // gimbal axis position along the link x axis
  double tilt_rad = 0.0;  // fixed tilt beta about y between gimbal and rotor
  int spin = 1;           // +1 / -1
  double max_thrust_N = 0.0;
  double drag_ratio_m = 0.0;  // m_f_rate: drag moment = drag_ratio_m * spin * thrust along u
  double sigma() const { return drag_ratio_m * spin; }
};

struct ArcSpec {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();  // in the link plane (x, y)
  double radius_m = 0.0;
  // Angular span about the centre, in a frame rotated by pi about z (so that angles in
  // (0, pi) lie on the -y side of the link, outside the polygon of links).
  double start_rad = 0.0;
  double end_rad = 0.0;
  // Radial depth of the frame's band (the radius is its outer edge): the twin's frame solid, and
  // the grasp faces, which are the band's inner corners at the frames' free ends.
  double depth_m = 0.03;
};

struct LinkSpec {
  std::string name;
  double length_m = 0.0;  // next joint (or end) along x
  RigidBody body;
  RigidBody gimbal;
  std::vector<RigidBody> extra_bodies;
  RotorSpec rotor;
  ArcSpec arc;
};

struct JointSpec {
  double lower_rad = 0.0, upper_rad = 0.0;
  double stall_torque_Nm = 0.0;
  double rate_limit_radps = 0.0;
};

struct VectoringSpec {
  double lower_rad = 0.0, upper_rad = 0.0;  // mechanical (multi-turn) range
  // Ranges the allocators may use, of the angle modulo 2 pi (in [-pi, pi]).
  double flight_lower_rad = 0.0, flight_upper_rad = 0.0;
  double ground_lower_rad = 0.0, ground_upper_rad = 0.0;
  double rate_limit_radps = 0.0;
  double stall_torque_Nm = 0.0;
};

struct ImuSpec {
  int link = 0;  // 0-based
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();
};

struct RobotDescription {
  std::string name;
  std::string source;  // file it was loaded from
  double gravity_mps2 = 9.80665;
  double total_mass_kg = 0.0;
  int baselink = 0;  // 0-based
  std::vector<LinkSpec> links;
  JointSpec joint;
  VectoringSpec vectoring;
  double friction_mu = 0.5;
  ImuSpec imu;
  Eigen::VectorXd standard_joint_angles_rad;
  // Shapes a user asks for by name (`delta cmd joints standard`); "standard" is always one.
  std::vector<std::pair<std::string, Eigen::VectorXd>> named_shapes_rad;
  // The end link whose end effector carries a switchable magnet (robot.magnet.link), 0-based;
  // -1: no magnet.
  int magnet_link = -1;
  const Eigen::VectorXd* NamedShape(const std::string& name) const;

  int link_count() const { return static_cast<int>(links.size()); }
  int joint_count() const { return link_count() - 1; }
};

// Loads and validates a description; throws runtime::ConfigError naming file and key
// (missing key, wrong sign, non-positive-definite inertia, inconsistent total mass, arcs that do
// not close into one circle in the standard shape).
RobotDescription LoadRobotDescription(const std::string& path);

// The paper's Appendix A extension: `n_links` (3..7) copies of the baselink module of `base`,
// joined at the regular-polygon angle 2*pi/n, with arcs re-centred (and their radius grown by the
// same clearance outside the links as the base design) so that the standard shape again closes
// into a circle around the links; rotor tilts and spins alternating as in the 3-link robot.
RobotDescription MakeChainDescription(const RobotDescription& base, int n_links);

// Checks the cross-field rules (also run by LoadRobotDescription); throws ConfigError.
void ValidateRobotDescription(const RobotDescription& d);

}  // namespace delta::model
