#include "twin/mjcf_builder.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

namespace delta::sim {

std::string LinkBodyName(int i) { return "link" + std::to_string(i + 1); }
std::string JointName(int j) { return "joint" + std::to_string(j + 1); }
std::string GimbalJointName(int i) { return "gimbal" + std::to_string(i + 1); }
std::string RotorSiteName(int i) { return "rotor" + std::to_string(i + 1); }

namespace {

std::string V(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.precision(17);
  os << v.x() << " " << v.y() << " " << v.z();
  return os.str();
}

// Mass, CoM and full inertia of the link body plus its extra bodies (the gimbal is its own body).
struct Inertial {
  double m = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
};

Inertial Combine(const model::LinkSpec& l) {
  Inertial r;
  std::vector<const model::RigidBody*> bodies = {&l.body};
  for (const auto& e : l.extra_bodies) bodies.push_back(&e);
  for (const auto* b : bodies) {
    r.m += b->mass_kg;
    r.c += b->mass_kg * b->com_m;
  }
  r.c /= r.m;
  for (const auto* b : bodies) {
    const Eigen::Vector3d d = b->com_m - r.c;
    r.I += b->inertia_kgm2 + b->mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return r;
}

std::string FullInertia(const Eigen::Matrix3d& I) {
  std::ostringstream os;
  os.precision(17);
  os << I(0, 0) << " " << I(1, 1) << " " << I(2, 2) << " " << I(0, 1) << " " << I(0, 2) << " " << I(1, 2);
  return os.str();
}

// The arc as a convex solid between its outer and inner radius, centred on the link plane.
std::string ArcMesh(const model::LinkSpec& l, const MjcfOptions& o) {
  const int facets = o.arc_facets;
  std::ostringstream os;
  os.precision(12);
  for (int k = 0; k <= facets; ++k) {
    const double a = l.arc.start_rad + (l.arc.end_rad - l.arc.start_rad) * k / facets;
    for (double r : {l.arc.radius_m, l.arc.radius_m - l.arc.depth_m}) {
      for (double z : {-0.5 * o.arc_width_m, 0.5 * o.arc_width_m}) {
        os << (l.arc.center_m.x() - r * std::cos(a)) << " " << (l.arc.center_m.y() - r * std::sin(a)) << " " << z
           << " ";
      }
    }
  }
  return os.str();
}

}  // namespace

std::string BuildMjcf(const model::RobotDescription& d, const MjcfOptions& o) {
  const int n = d.link_count(), b = d.baselink;
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"" << d.name << "\">\n"
    << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n"
    << "  <option timestep=\"" << o.timestep_s
    << "\" integrator=\"implicit\" cone=\"elliptic\" impratio=\"10\" noslip_iterations=\"" << o.noslip_iterations
    << "\" gravity=\"0 0 " << -d.gravity_mps2 << "\"/>\n"
    << "  <size nconmax=\"50\" njmax=\"200\"/>\n  <asset>\n";
  for (int i = 0; i < n; ++i)
    x << "    <mesh name=\"arc" << i + 1 << "\" vertex=\"" << ArcMesh(d.links[static_cast<size_t>(i)], o) << "\"/>\n";
  x << o.extra_asset_xml << "  </asset>\n  <worldbody>\n"
    << "    <geom name=\"ground\" type=\"plane\" size=\"50 50 0.1\" friction=\"" << o.ground_friction
    << " 0.005 0.0001\"/>\n";
  // One link body: inertial, arc geom, gimbal child with the rotor site; children appended by caller.
  auto link_open = [&](int i, const std::string& pos, const std::string& joint_xml, int indent) {
    const auto& l = d.links[static_cast<size_t>(i)];
    const std::string pad(static_cast<size_t>(indent), ' ');
    const Inertial in = Combine(l);
    x << pad << "<body name=\"" << LinkBodyName(i) << "\" pos=\"" << pos << "\">\n" << joint_xml;
    x << pad << "  <inertial pos=\"" << V(in.c) << "\" mass=\"" << in.m << "\" fullinertia=\"" << FullInertia(in.I)
      << "\"/>\n";
    x << pad << "  <geom type=\"mesh\" mesh=\"arc" << i + 1 << "\" condim=\"3\" friction=\"" << o.ground_friction
      << " 0.005 0.0001\"/>\n";
    x << pad << "  <body name=\"gimbal_body" << i + 1 << "\" pos=\"" << l.rotor.x_m << " 0 0\">\n";
    x << pad << "    <joint name=\"" << GimbalJointName(i) << "\" type=\"hinge\" axis=\"1 0 0\" damping=\"0.1\"/>\n";
    x << pad << "    <inertial pos=\"" << V(l.gimbal.com_m - Eigen::Vector3d(l.rotor.x_m, 0, 0)) << "\" mass=\""
      << l.gimbal.mass_kg << "\" fullinertia=\"" << FullInertia(l.gimbal.inertia_kgm2) << "\"/>\n";
    const Eigen::Quaterniond q(Eigen::AngleAxisd(l.rotor.tilt_rad, Eigen::Vector3d::UnitY()));
    x << pad << "    <site name=\"" << RotorSiteName(i) << "\" quat=\"" << q.w() << " " << q.x() << " " << q.y() << " "
      << q.z() << "\" size=\"0.01\"/>\n";
    x << pad << "  </body>\n";
  };
  const Eigen::Vector3d imu_pos = d.imu.position_m;
  // Baselink with the free joint and the IMU.
  link_open(b, "0 0 " + std::to_string(o.initial_height_m), "      <freejoint name=\"root\"/>\n", 4);
  x << "      <site name=\"" << kImuSite << "\" pos=\"" << V(imu_pos) << "\" size=\"0.01\"/>\n";
  // Links after the baselink: child at the parent's length, hinge +z at the child origin.
  int depth = 0;
  for (int i = b + 1; i < n; ++i, ++depth) {
    const auto& parent = d.links[static_cast<size_t>(i - 1)];
    link_open(i, std::to_string(parent.length_m) + " 0 0",
              "      <joint name=\"" + JointName(i - 1) + "\" type=\"hinge\" axis=\"0 0 1\" range=\"" +
                  std::to_string(d.joint.lower_rad) + " " + std::to_string(d.joint.upper_rad) +
                  "\" damping=\"0.9\" frictionloss=\"0.05\"/>\n",
              6 + 2 * depth);
  }
  for (int k = 0; k < depth; ++k) x << "      </body>\n";
  // Links before the baselink: the child sits at -its own length; the joint at the child's end
  // turns the child by -q (joint i joins link i and i+1, measured from link i).
  depth = 0;
  for (int i = b - 1; i >= 0; --i, ++depth) {
    const auto& l = d.links[static_cast<size_t>(i)];
    link_open(i, std::to_string(-l.length_m) + " 0 0",
              "      <joint name=\"" + JointName(i) + "\" type=\"hinge\" pos=\"" + std::to_string(l.length_m) +
                  " 0 0\" axis=\"0 0 -1\" range=\"" + std::to_string(d.joint.lower_rad) + " " +
                  std::to_string(d.joint.upper_rad) + "\" damping=\"0.9\" frictionloss=\"0.05\"/>\n",
              6 + 2 * depth);
  }
  for (int k = 0; k < depth; ++k) x << "      </body>\n";
  // The scene's objects after the robot: the robot's free joint stays the model's first.
  x << "    </body>\n" << o.extra_worldbody_xml << "  </worldbody>\n";
  if (!o.extra_equality_xml.empty()) x << "  <equality>\n" << o.extra_equality_xml << "  </equality>\n";
  x << "  <actuator>\n";
  for (int i = 0; i < n; ++i) {
    const auto& r = d.links[static_cast<size_t>(i)].rotor;
    x << "    <general name=\"thrust" << i + 1 << "\" site=\"" << RotorSiteName(i) << "\" gear=\"0 0 1 0 0 "
      << r.sigma() << "\" ctrlrange=\"0 " << r.max_thrust_N << "\"/>\n";
  }
  for (int j = 0; j < d.joint_count(); ++j) {
    x << "    <position name=\"servo_" << JointName(j) << "\" joint=\"" << JointName(j) << "\" kp=\"60\" forcerange=\""
      << -d.joint.stall_torque_Nm << " " << d.joint.stall_torque_Nm << "\"/>\n";
  }
  for (int i = 0; i < n; ++i) {
    x << "    <position name=\"servo_" << GimbalJointName(i) << "\" joint=\"" << GimbalJointName(i)
      << "\" kp=\"8\" forcerange=\"" << -d.vectoring.stall_torque_Nm << " " << d.vectoring.stall_torque_Nm << "\"/>\n";
  }
  x << "  </actuator>\n  <sensor>\n"
    << "    <accelerometer name=\"acc\" site=\"" << kImuSite << "\"/>\n"
    << "    <gyro name=\"gyro\" site=\"" << kImuSite << "\"/>\n"
    << "  </sensor>\n</mujoco>\n";
  return x.str();
}

}  // namespace delta::sim
