#include "delta/model/robot_description.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "delta/core/error.hpp"
#include "delta/core/yaml_file.hpp"

namespace delta::model {

using core::ConfigError;

namespace {

// Reads typed values out of a YAML tree, naming "file:line: key" in every error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  YAML::Node Child(const YAML::Node& n, const std::string& key, const std::string& path) const {
    if (!n.IsMap()) throw ConfigError(Where(n, path) + " must be a map");
    YAML::Node c = n[key];
    if (!c) throw ConfigError(Where(n, path) + ": missing key '" + Join(path, key) + "'");
    return c;
  }
  double Number(const YAML::Node& n, const std::string& key, const std::string& path) const {
    const YAML::Node c = Child(n, key, path);
    try {
      return c.as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(Where(c, Join(path, key)) + ": expected a number, got '" + Text(c) + "'");
    }
  }
  double Positive(const YAML::Node& n, const std::string& key, const std::string& path) const {
    const double v = Number(n, key, path);
    if (!(v > 0.0)) throw ConfigError(Where(n[key], Join(path, key)) + ": must be > 0, got " + Fmt(v));
    return v;
  }
  int Integer(const YAML::Node& n, const std::string& key, const std::string& path) const {
    const YAML::Node c = Child(n, key, path);
    try {
      return c.as<int>();
    } catch (const YAML::Exception&) {
      throw ConfigError(Where(c, Join(path, key)) + ": expected an integer, got '" + Text(c) + "'");
    }
  }
  Eigen::VectorXd Vector(const YAML::Node& n, const std::string& key, const std::string& path, int size) const {
    const YAML::Node c = Child(n, key, path);
    if (!c.IsSequence() || (size >= 0 && static_cast<int>(c.size()) != size)) {
      throw ConfigError(Where(c, Join(path, key)) + ": expected a list of " +
                        (size >= 0 ? std::to_string(size) : std::string("numbers")));
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(c.size()));
    for (size_t i = 0; i < c.size(); ++i) {
      try {
        v[static_cast<Eigen::Index>(i)] = c[i].as<double>();
      } catch (const YAML::Exception&) {
        throw ConfigError(Where(c[i], Join(path, key) + "[" + std::to_string(i) + "]") + ": expected a number");
      }
    }
    return v;
  }
  std::string Where(const YAML::Node& n, const std::string& key) const {
    return file_ + ":" + std::to_string(n.Mark().line + 1) + ": " + key;
  }
  static std::string Join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

 private:
  static std::string Text(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : "(not a scalar)"; }
  static std::string Fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  std::string file_;
};

RigidBody ReadBody(const Reader& r, const YAML::Node& n, const std::string& path, const std::string& name) {
  RigidBody b;
  b.name = n["name"] ? n["name"].as<std::string>() : name;
  b.mass_kg = r.Positive(n, "mass_kg", path);
  b.com_m = r.Vector(n, "com_m", path, 3);
  const Eigen::VectorXd i = r.Vector(n, "inertia_kgm2", path, 6);  // ixx iyy izz ixy ixz iyz
  b.inertia_kgm2 << i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(b.inertia_kgm2);
  if (es.eigenvalues().minCoeff() <= 0.0) {
    throw ConfigError(r.Where(n["inertia_kgm2"], Reader::Join(path, "inertia_kgm2")) +
                      ": inertia is not positive definite (smallest eigenvalue " +
                      std::to_string(es.eigenvalues().minCoeff()) + ")");
  }
  return b;
}

}  // namespace

const Eigen::VectorXd* RobotDescription::NamedShape(const std::string& name) const {
  for (const auto& [n, q] : named_shapes_rad) {
    if (n == name) return &q;
  }
  return nullptr;
}

void ValidateRobotDescription(const RobotDescription& d) {
  const std::string f = d.source.empty() ? std::string("robot description") : d.source;
  if (d.link_count() < 3 || d.link_count() > 7)
    throw ConfigError(f + ": robot.links: 3 to 7 links supported, got " + std::to_string(d.link_count()));
  if (d.baselink < 0 || d.baselink >= d.link_count())
    throw ConfigError(f + ": robot.baselink: must name one of the links (1.." + std::to_string(d.link_count()) + ")");
  if (d.standard_joint_angles_rad.size() != d.joint_count()) {
    throw ConfigError(f + ": robot.standard_joint_angles_rad: expected " + std::to_string(d.joint_count()) + " angles");
  }
  if (d.magnet_link != -1 && d.magnet_link != 0 && d.magnet_link != d.link_count() - 1)
    throw ConfigError(f + ": robot.magnet.link: the magnet sits on an end link's end effector (1 or " +
                      std::to_string(d.link_count()) + "), got " + std::to_string(d.magnet_link + 1));
  for (const auto& [name, q] : d.named_shapes_rad) {
    if (q.size() != d.joint_count())
      throw ConfigError(f + ": robot.named_shapes_rad." + name + ": expected " + std::to_string(d.joint_count()) +
                        " angles");
    if (q.minCoeff() < d.joint.lower_rad - 1e-7 || q.maxCoeff() > d.joint.upper_rad + 1e-7) {
      throw ConfigError(f + ": robot.named_shapes_rad." + name + ": outside the joint limits");
    }
  }
  double m = 0.0;
  for (const auto& l : d.links) {
    m += l.body.mass_kg + l.gimbal.mass_kg;
    for (const auto& b : l.extra_bodies) m += b.mass_kg;
  }
  if (std::abs(m - d.total_mass_kg) > 1e-3) {
    throw ConfigError(f + ": robot.total_mass_kg: " + std::to_string(d.total_mass_kg) + " kg but the bodies sum to " +
                      std::to_string(m) + " kg");
  }
  // In the standard shape every arc must share one centre and radius and the spans must add to
  // a full turn: then the frames form one circle and the robot rolls like a wheel.
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  Eigen::Vector2d o = Eigen::Vector2d::Zero();
  Eigen::Vector2d first_centre;
  double span = 0.0;
  for (int i = 0; i < d.link_count(); ++i) {
    const auto& l = d.links[static_cast<size_t>(i)];
    const Eigen::Vector2d c = o + R * l.arc.center_m;
    if (i == 0) first_centre = c;
    const std::string key = f + ": robot.links[" + std::to_string(i) + "].arc";
    if ((c - first_centre).norm() > 2e-3) {
      throw ConfigError(key + ": in the standard shape its centre is " +
                        std::to_string((c - first_centre).norm() * 1e3) +
                        " mm from link 1's: the frames do not close into a circle");
    }
    if (std::abs(l.arc.radius_m - d.links[0].arc.radius_m) > 1e-6)
      throw ConfigError(key + ".radius_m: all arcs must have the same radius");
    if (!(l.arc.end_rad > l.arc.start_rad)) throw ConfigError(key + ": end_rad must be greater than start_rad");
    span += l.arc.end_rad - l.arc.start_rad;
    o += R * Eigen::Vector2d(l.length_m, 0.0);
    if (i + 1 < d.link_count()) {
      const double q = d.standard_joint_angles_rad[i];
      R = R * Eigen::Rotation2Dd(q).toRotationMatrix();
    }
  }
  if (std::abs(span - 2.0 * M_PI) > 1e-3) {
    throw ConfigError(f + ": robot.links[].arc: spans add to " + std::to_string(span) + " rad, not a full circle");
  }
}

namespace {

void ReadJoint(const Reader& r, const YAML::Node& robot, RobotDescription& d) {
  const YAML::Node j = r.Child(robot, "joint", "robot");
  if (r.Child(j, "axis", "robot.joint").as<std::string>() != "z")
    throw ConfigError(r.Where(j["axis"], "robot.joint.axis") + ": only 'z' (in-plane folding) is supported");
  d.joint.lower_rad = r.Number(j, "lower_rad", "robot.joint");
  d.joint.upper_rad = r.Number(j, "upper_rad", "robot.joint");
  if (!(d.joint.upper_rad > d.joint.lower_rad))
    throw ConfigError(r.Where(j, "robot.joint") + ": upper_rad must exceed lower_rad");
  d.joint.stall_torque_Nm = r.Positive(j, "stall_torque_Nm", "robot.joint");
  d.joint.rate_limit_radps = r.Positive(j, "rate_limit_radps", "robot.joint");
}

void ReadVectoring(const Reader& r, const YAML::Node& robot, RobotDescription& d) {
  const YAML::Node v = r.Child(robot, "vectoring", "robot");
  d.vectoring.lower_rad = r.Number(v, "lower_rad", "robot.vectoring");
  d.vectoring.upper_rad = r.Number(v, "upper_rad", "robot.vectoring");
  if (!(d.vectoring.upper_rad > d.vectoring.lower_rad))
    throw ConfigError(r.Where(v, "robot.vectoring") + ": upper_rad must exceed lower_rad");
  auto allocator_range = [&](const std::string& key, double& lo, double& hi) {
    const Eigen::VectorXd range = r.Vector(v, key, "robot.vectoring", 2);
    lo = range[0];
    hi = range[1];
    // The description writes pi to 8 digits; 1e-6 absorbs that rounding.
    if (!(hi > lo) || lo < -M_PI - 1e-6 || hi > M_PI + 1e-6) {
      throw ConfigError(r.Where(v[key], "robot.vectoring." + key) +
                        ": needs lower < upper within [-pi, pi] (angle modulo 2 pi)");
    }
  };
  allocator_range("flight_range_rad", d.vectoring.flight_lower_rad, d.vectoring.flight_upper_rad);
  allocator_range("ground_range_rad", d.vectoring.ground_lower_rad, d.vectoring.ground_upper_rad);
  d.vectoring.rate_limit_radps = r.Positive(v, "rate_limit_radps", "robot.vectoring");
  d.vectoring.stall_torque_Nm = r.Positive(v, "stall_torque_Nm", "robot.vectoring");
}

// robot.links[i] (`p`): body, gimbal, extra bodies, rotor and contact arc.
LinkSpec ReadLink(const Reader& r, const YAML::Node& n, const std::string& p) {
  LinkSpec l;
  l.name = r.Child(n, "name", p).as<std::string>();
  l.length_m = r.Positive(n, "length_m", p);
  l.body = ReadBody(r, r.Child(n, "body", p), p + ".body", l.name);
  l.gimbal = ReadBody(r, r.Child(n, "gimbal", p), p + ".gimbal", l.name + "_gimbal");
  if (n["extra_bodies"]) {
    for (size_t k = 0; k < n["extra_bodies"].size(); ++k) {
      l.extra_bodies.push_back(
          ReadBody(r, n["extra_bodies"][k], p + ".extra_bodies[" + std::to_string(k) + "]", "extra"));
    }
  }
  const YAML::Node ro = r.Child(n, "rotor", p);
  const std::string rp = p + ".rotor";
  l.rotor.x_m = r.Number(ro, "x_m", rp);
  if (l.rotor.x_m < 0 || l.rotor.x_m > l.length_m)
    throw ConfigError(r.Where(ro["x_m"], rp + ".x_m") + ": must lie on the link (0.." + std::to_string(l.length_m) +
                      " m)");
  l.rotor.tilt_rad = r.Number(ro, "tilt_rad", rp);
  if (std::abs(l.rotor.tilt_rad) >= M_PI / 2)
    throw ConfigError(r.Where(ro["tilt_rad"], rp + ".tilt_rad") + ": |tilt| must be below pi/2");
  l.rotor.spin = r.Integer(ro, "spin", rp);
  if (l.rotor.spin != 1 && l.rotor.spin != -1)
    throw ConfigError(r.Where(ro["spin"], rp + ".spin") + ": must be +1 or -1");
  l.rotor.max_thrust_N = r.Positive(ro, "max_thrust_N", rp);
  l.rotor.drag_ratio_m = r.Number(ro, "drag_ratio_m", rp);
  const YAML::Node a = r.Child(n, "arc", p);
  const std::string ap = p + ".arc";
  l.arc.center_m = r.Vector(a, "center_m", ap, 2);
  l.arc.radius_m = r.Positive(a, "radius_m", ap);
  l.arc.start_rad = r.Number(a, "start_rad", ap);
  l.arc.end_rad = r.Number(a, "end_rad", ap);
  if (a["depth_m"]) l.arc.depth_m = r.Positive(a, "depth_m", ap);
  if (l.arc.depth_m >= l.arc.radius_m) throw ConfigError(r.Where(a, ap) + ": depth_m must be below radius_m");
  return l;
}

void ReadNamedShapes(const Reader& r, const YAML::Node& robot, RobotDescription& d) {
  if (const YAML::Node shapes = robot["named_shapes_rad"]) {
    if (!shapes.IsMap())
      throw ConfigError(r.Where(shapes, "robot.named_shapes_rad") + " must map names to joint angle lists");
    for (const auto& kv : shapes) {
      const std::string name = kv.first.as<std::string>();
      if (name == "standard")
        throw ConfigError(r.Where(kv.first, "robot.named_shapes_rad") + ": 'standard' is standard_joint_angles_rad");
      d.named_shapes_rad.emplace_back(name, r.Vector(shapes, name, "robot.named_shapes_rad", -1));
    }
  }
}

}  // namespace

RobotDescription LoadRobotDescription(const std::string& path) {
  const YAML::Node root = core::LoadYamlFile(path, "robot description");
  const Reader r(path);
  RobotDescription d;
  d.source = path;
  const YAML::Node robot = r.Child(root, "robot", "");
  d.name = r.Child(robot, "name", "robot").as<std::string>();
  d.gravity_mps2 = r.Positive(robot, "gravity_mps2", "robot");
  d.total_mass_kg = r.Positive(robot, "total_mass_kg", "robot");
  d.baselink = r.Integer(robot, "baselink", "robot") - 1;
  ReadJoint(r, robot, d);
  ReadVectoring(r, robot, d);
  d.friction_mu = r.Positive(r.Child(robot, "contact", "robot"), "friction_mu", "robot.contact");
  const YAML::Node imu = r.Child(robot, "imu", "robot");
  d.imu.link = r.Integer(imu, "link", "robot.imu") - 1;
  d.imu.position_m = r.Vector(imu, "position_m", "robot.imu", 3);
  d.imu.rpy_rad = r.Vector(imu, "rpy_rad", "robot.imu", 3);
  const YAML::Node links = r.Child(robot, "links", "robot");
  if (!links.IsSequence()) throw ConfigError(r.Where(links, "robot.links") + " must be a list");
  for (size_t i = 0; i < links.size(); ++i) {
    const std::string p = "robot.links[" + std::to_string(i) + "]";
    const YAML::Node n = links[i];
    d.links.push_back(ReadLink(r, n, p));
  }
  d.standard_joint_angles_rad = r.Vector(robot, "standard_joint_angles_rad", "robot", -1);
  d.named_shapes_rad.emplace_back("standard", d.standard_joint_angles_rad);
  ReadNamedShapes(r, robot, d);
  if (const YAML::Node magnet = robot["magnet"]) d.magnet_link = r.Integer(magnet, "link", "robot.magnet") - 1;
  if (d.imu.link < 0 || d.imu.link >= d.link_count())
    throw ConfigError(r.Where(imu, "robot.imu.link") + ": no such link");
  ValidateRobotDescription(d);
  return d;
}

RobotDescription MakeChainDescription(const RobotDescription& base, int n) {
  if (n < 3 || n > 7) throw ConfigError("MakeChainDescription: 3 to 7 links supported, got " + std::to_string(n));
  RobotDescription d = base;
  d.name = base.name + "_" + std::to_string(n) + "link";
  d.links.clear();
  const LinkSpec& module = base.links[static_cast<size_t>(base.baselink)];
  const double L = module.length_m;
  const double turn = 2.0 * M_PI / n;
  // Regular n-gon of side L: the centroid sits L / (2 tan(pi/n)) to the left of each side. The
  // frames keep the base design's clearance outside the links (radius minus apothem).
  const Eigen::Vector2d centre(L / 2.0, L / (2.0 * std::tan(M_PI / n)));
  const double clearance = module.arc.radius_m - module.arc.center_m.y();
  const double radius = centre.y() + clearance;
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    LinkSpec l = module;
    l.name = "link" + std::to_string(i + 1);
    l.extra_bodies.clear();
    l.arc.center_m = centre;
    l.arc.radius_m = radius;
    l.arc.start_rad = M_PI / 2 - turn / 2;
    l.arc.end_rad = M_PI / 2 + turn / 2;
    // Rotor pattern of the 3-link robot repeated: tilts (-,+,-), spins (+,-,+).
    const auto& pattern = base.links[static_cast<size_t>(i % base.link_count())].rotor;
    l.rotor.tilt_rad = pattern.tilt_rad;
    l.rotor.spin = (i % 2 == 0) ? 1 : -1;
    total += l.body.mass_kg + l.gimbal.mass_kg;
    d.links.push_back(l);
  }
  d.baselink = n / 2;
  for (const auto& b : base.links[static_cast<size_t>(base.baselink)].extra_bodies) {
    d.links[static_cast<size_t>(d.baselink)].extra_bodies.push_back(b);
    total += b.mass_kg;
  }
  d.total_mass_kg = total;
  d.imu.link = d.baselink;
  if (base.magnet_link > 0) d.magnet_link = n - 1;  // on the last link as on the base's
  d.standard_joint_angles_rad = Eigen::VectorXd::Constant(n - 1, turn);
  d.named_shapes_rad = {{"standard", d.standard_joint_angles_rad}};
  d.source = base.source + " (x" + std::to_string(n) + " module)";
  ValidateRobotDescription(d);
  return d;
}

}  // namespace delta::model
