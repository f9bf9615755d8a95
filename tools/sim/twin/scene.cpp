#include "twin/scene.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "delta/core/error.hpp"
#include "delta/core/yaml_file.hpp"
#include "twin/mjcf_builder.hpp"

namespace delta::sim {

namespace {

using core::ConfigError;

constexpr double kLadderBeyondHandM = 0.3;  // the column's axis from the hand, away from the start

// Reads a prop's keys, each at most once, refusing the unknown ones (a typo is not a default).
class PropReader {
 public:
  PropReader(const std::string& where, const YAML::Node& n) : where_(where), node_(n) {
    if (!n.IsMap()) throw ConfigError(where + ": a prop is a map of keys");
  }
  double Number(const char* key, double fallback, double lo, double hi) {
    used_.push_back(key);
    if (!node_[key]) return fallback;
    return Number(node_[key], key, lo, hi);
  }
  double Number(const YAML::Node& n, const std::string& key, double lo, double hi) const {
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(where_ + "." + key + ": not a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << where_ << "." << key << ": " << v << " outside [" << lo << ", " << hi << "]";
      throw ConfigError(os.str());
    }
    return v;
  }
  std::string Text(const char* key, const std::string& fallback) {
    used_.push_back(key);
    return node_[key] ? node_[key].as<std::string>() : fallback;
  }
  Eigen::Vector3d Position() { return Point("position_m"); }
  // A point [x, y, z] in metres at or above the floor (required).
  Eigen::Vector3d Point(const char* key) {
    used_.push_back(key);
    const YAML::Node p = node_[key];
    const std::string k(key);
    if (!p || !p.IsSequence() || p.size() != 3) throw ConfigError(where_ + "." + k + ": needs [x, y, z] in metres");
    Eigen::Vector3d v(Number(p[0], k + "[0]", -1e3, 1e3), Number(p[1], k + "[1]", -1e3, 1e3),
                      Number(p[2], k + "[2]", -1e3, 1e3));
    if (v.z() < 0.0) throw ConfigError(where_ + "." + k + ": below the floor");
    return v;
  }
  Eigen::Vector3d Size(const char* key, const Eigen::Vector3d& fallback) {
    used_.push_back(key);
    const YAML::Node n = node_[key];
    if (!n) return fallback;
    if (!n.IsSequence() || n.size() != 3) throw ConfigError(where_ + "." + key + ": needs [x, y, z] in metres");
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = Number(n[k], std::string(key) + "[" + std::to_string(k) + "]", 0.01, 2.0);
    return v;
  }
  void CheckAllKnown() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (std::find(used_.begin(), used_.end(), k) == used_.end())
        throw ConfigError(where_ + ": unknown key '" + k + "'");
    }
  }

 private:
  std::string where_;
  YAML::Node node_;
  std::vector<std::string> used_;
};

PropSpec ReadProp(const std::string& where, const YAML::Node& n) {
  PropReader r(where, n);
  PropSpec p;
  p.name = r.Text("name", "");
  if (p.name.empty()) throw ConfigError(where + ".name: every prop needs a name");
  const std::string kind = r.Text("kind", "");
  if (kind == "button")
    p.kind = PropKind::kButton;
  else if (kind == "sliding_door")
    p.kind = PropKind::kSlidingDoor;
  else if (kind == "box")
    p.kind = PropKind::kBox;
  else if (kind == "tool")
    p.kind = PropKind::kTool;
  else
    throw ConfigError(where + ".kind: '" + kind + "' is not one of button, sliding_door, box, tool");
  p.position_m = r.Position();
  p.facing_rad = r.Number("facing_rad", 0.0, -2 * M_PI, 2 * M_PI);
  if (p.kind == PropKind::kButton) {
    p.diameter_m = r.Number("diameter_m", p.diameter_m, 0.005, 0.5);
    p.travel_m = r.Number("travel_m", p.travel_m, 0.001, 0.05);
    p.pressed_at_m = r.Number("pressed_at_m", p.pressed_at_m, 0.0005, p.travel_m);
    p.stiffness_Npm = r.Number("stiffness_Npm", p.stiffness_Npm, 1.0, 1e5);
    p.damping_Nspm = r.Number("damping_Nspm", p.damping_Nspm, 0.0, 1e3);
  } else if (p.kind == PropKind::kBox) {
    p.box_size_m = r.Size("size_m", p.box_size_m);
    p.box_mass_kg = r.Number("mass_kg", p.box_mass_kg, 0.005, 10.0);
    p.box_friction = r.Number("friction", p.box_friction, 0.05, 3.0);
    p.sponge_time_constant_s = r.Number("sponge_time_constant_s", p.sponge_time_constant_s, 0.002, 0.2);
  } else if (p.kind == PropKind::kTool) {
    p.box_size_m = r.Size("size_m", p.tool_size_m);
    p.box_mass_kg = r.Number("mass_kg", 0.1, 0.005, 2.0);
    p.box_friction = r.Number("friction", 0.8, 0.05, 3.0);
    p.hand_m = r.Point("hand_m");
    p.hand_reach_m = r.Number("hand_reach_m", p.hand_reach_m, 0.02, 1.0);
  } else {
    p.opening_m = r.Number("opening_m", p.opening_m, 0.05, 3.0);
    p.friction_N = r.Number("friction_N", p.friction_N, 0.0, 200.0);
    p.door_damping_Nspm = r.Number("damping_Nspm", p.door_damping_Nspm, 0.0, 1e3);
    p.panel_mass_kg = r.Number("panel_mass_kg", p.panel_mass_kg, 0.1, 100.0);
    p.handle_protrusion_m = r.Number("handle_protrusion_m", p.handle_protrusion_m, 0.02, 0.3);
    p.handle_friction = r.Number("handle_friction", p.handle_friction, 0.0, 3.0);
    const std::string opens = r.Text("opens", "left");
    if (opens != "left" && opens != "right")
      throw ConfigError(where + ".opens: '" + opens + "' is not one of left, right");
    p.opens_sign = opens == "left" ? 1.0 : -1.0;
  }
  r.CheckAllKnown();
  return p;
}

std::string V(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.precision(12);
  os << v.x() << " " << v.y() << " " << v.z();
  return os.str();
}

void ButtonMjcf(const PropSpec& p, std::ostringstream& x) {
  const double z0 = p.position_m.z(), h = p.thickness_m, wall_h = z0 + 0.3;
  // The wall behind the disc, standing on the floor, its face clear of the disc's travel: the
  // disc's body hangs from a static body, i.e. from the world, and MuJoCo collides a body with
  // the world's geoms (no parent-child exclusion there).
  const double face = -h - p.travel_m - 0.002;
  x << "      <geom name=\"" << p.name << "_wall\" type=\"box\" size=\"0.02 0.3 " << 0.5 * wall_h << "\" pos=\""
    << V({face - 0.02, 0.0, 0.5 * wall_h - z0}) << "\" rgba=\"0.8 0.8 0.75 1\"/>\n"
    << "      <body name=\"" << PropBodyName(p) << "\">\n"
    << "        <joint name=\"" << PropJointName(p) << "\" type=\"slide\" axis=\"-1 0 0\" range=\"0 " << p.travel_m
    << "\" stiffness=\"" << p.stiffness_Npm << "\" springref=\"0\" damping=\"" << p.damping_Nspm
    << "\" solreflimit=\"0.004 1\"/>\n"
    << "        <geom type=\"cylinder\" size=\"" << 0.5 * p.diameter_m << " " << 0.5 * h << "\" pos=\"" << -0.5 * h
    << " 0 0\" zaxis=\"1 0 0\" mass=\"0.02\" rgba=\"0.9 0.1 0.1 1\"/>\n"
    << "      </body>\n";
}

void DoorMjcf(const PropSpec& p, std::ostringstream& x) {
  const double z0 = p.position_m.z(), panel_h = 1.8, panel_w = 0.9, t = 0.015;
  x << "      <body name=\"" << PropBodyName(p) << "\">\n"
    << "        <joint name=\"" << PropJointName(p) << "\" type=\"slide\" axis=\"0 " << p.opens_sign
    << " 0\" range=\"0 " << p.opening_m << "\" frictionloss=\"" << p.friction_N << "\" damping=\""
    << p.door_damping_Nspm << "\"/>\n"
    << "        <geom name=\"" << p.name << "_leaf\" type=\"box\" size=\"" << t << " " << 0.5 * panel_w << " "
    << 0.5 * panel_h << "\" pos=\"" << V({-p.handle_protrusion_m - t, 0.0, 0.02 + 0.5 * panel_h - z0}) << "\" mass=\""
    << p.panel_mass_kg << "\" rgba=\"0.6 0.45 0.3 1\"/>\n"
    << "        <geom name=\"" << p.name << "_handle\" type=\"cylinder\" size=\"" << p.handle_radius_m << " "
    << 0.5 * p.handle_length_m << "\" mass=\"0.1\" priority=\"1\" friction=\"" << p.handle_friction
    << " 0.005 0.0001\" rgba=\"0.7 0.7 0.7 1\"/>\n"
    << "      </body>\n";
}

// A free body with sponge on its faces: soft contact (solref time constant, as the reference's S1
// proposes 0.02 s) and the sponge's friction, torsional too (condim 4): a frame pressed into
// sponge meets it over a patch (about 2 cm: the torsional coefficient's length), not at a point.
// Without it the two grasp contacts are a frictionless hinge about the line between them and the
// box swings (measured: it turned 2.4 rad and fell 0.3 s after the hand let go).
void BoxMjcf(const PropSpec& p, const std::string& pose, std::ostringstream& x) {
  x << "    <body name=\"" << PropBodyName(p) << "\" " << pose << ">\n"
    << "      <freejoint name=\"" << PropJointName(p) << "\"/>\n"
    << "      <geom name=\"" << p.name << "_geom\" type=\"box\" size=\"" << V(0.5 * p.box_size_m) << "\" mass=\""
    << p.box_mass_kg << "\" condim=\"4\" friction=\"" << p.box_friction << " 0.02 0.0001\" solref=\""
    << p.sponge_time_constant_s << " 1\" solimp=\"0.9 0.95 0.001\" rgba=\"0.9 0.75 0.3 1\"/>\n"
    << "    </body>\n";
}

// A tool lying on the floor (a free body), and beside the person's hand a ladder column (a
// static geom of the world's, so the robot collides with it as with a real one).
void ToolMjcf(const Scene& s, const PropSpec& p, const std::string& pose, const Eigen::Vector2d& start_xy,
              double start_yaw_rad, std::ostringstream& x) {
  x << "    <body name=\"" << PropBodyName(p) << "\" " << pose << ">\n"
    << "      <freejoint name=\"" << PropJointName(p) << "\"/>\n"
    << "      <geom name=\"" << p.name << "_geom\" type=\"box\" size=\"" << V(0.5 * p.box_size_m) << "\" mass=\""
    << p.box_mass_kg << "\" friction=\"" << p.box_friction << " 0.005 0.0001\" rgba=\"0.2 0.4 0.9 1\"/>\n"
    << "    </body>\n";
  const Eigen::Vector3d hand = ScenePointW(s, p.hand_m, start_xy, start_yaw_rad);
  const Eigen::Vector2d from_start = (hand.head<2>() - start_xy).normalized();
  const Eigen::Vector2d column = hand.head<2>() + kLadderBeyondHandM * from_start;
  const double h = hand.z() + 0.3;
  x << "    <geom name=\"" << p.name << "_ladder\" type=\"cylinder\" size=\"0.03 " << 0.5 * h << "\" pos=\""
    << V({column.x(), column.y(), 0.5 * h}) << "\" rgba=\"0.6 0.6 0.6 1\"/>\n"
    << "    <site name=\"" << PropHandName(p) << "_site\" type=\"sphere\" size=\"0.04\" pos=\"" << V(hand)
    << "\" rgba=\"0.95 0.7 0.6 0.8\"/>\n";
}

}  // namespace

Eigen::Vector3d ScenePointW(const Scene& s, const Eigen::Vector3d& p, const Eigen::Vector2d& start_xy,
                            double start_yaw_rad) {
  if (!s.relative_to_start) return p;
  const Eigen::Vector2d xy = start_xy + Eigen::Rotation2Dd(start_yaw_rad) * p.head<2>();
  return {xy.x(), xy.y(), p.z()};
}

Scene LoadScene(const std::string& path) {
  const YAML::Node root = core::LoadYamlFile(path, "scene file");
  Scene s;
  s.path = path;
  const std::string frame = root["frame"] ? root["frame"].as<std::string>() : "world";
  if (frame != "world" && frame != "start")
    throw ConfigError(path + ": frame: '" + frame + "' is not one of world, start");
  s.relative_to_start = frame == "start";
  if (!root["props"] || !root["props"].IsSequence() || root["props"].size() == 0)
    throw ConfigError(path + ": props: needs a list of at least one prop");
  for (size_t i = 0; i < root["props"].size(); ++i) {
    s.props.push_back(ReadProp(path + ": props[" + std::to_string(i) + "]", root["props"][i]));
    for (size_t k = 0; k + 1 < s.props.size(); ++k) {
      if (s.props[k].name == s.props.back().name)
        throw ConfigError(path + ": props[" + std::to_string(i) + "].name: '" + s.props.back().name + "' used twice");
    }
  }
  if (s.props.size() > kMaxProps)
    throw ConfigError(path + ": props: " + std::to_string(s.props.size()) + " props, at most " +
                      std::to_string(kMaxProps) + " (what delta/sim/props carries)");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "frame" && k != "props") throw ConfigError(path + ": unknown key '" + k + "'");
  }
  return s;
}

Eigen::Vector3d PropOriginW(const Scene& s, const PropSpec& p, const Eigen::Vector2d& start_xy, double start_yaw_rad) {
  return ScenePointW(s, p.position_m, start_xy, start_yaw_rad);
}

double PropFacingW(const Scene& s, const PropSpec& p, double start_yaw_rad) {
  return s.relative_to_start ? p.facing_rad + start_yaw_rad : p.facing_rad;
}

std::string SceneMjcf(const Scene& s, const Eigen::Vector2d& start_xy, double start_yaw_rad) {
  std::ostringstream x;
  x.precision(12);
  for (const auto& p : s.props) {
    const std::string pose = "pos=\"" + V(PropOriginW(s, p, start_xy, start_yaw_rad)) + "\" euler=\"0 0 " +
                             std::to_string(PropFacingW(s, p, start_yaw_rad)) + "\"";
    // A free joint only on a body of the world's: the box is its own frame F.
    if (p.kind == PropKind::kBox) {
      BoxMjcf(p, pose, x);
      continue;
    }
    if (p.kind == PropKind::kTool) {
      ToolMjcf(s, p, pose, start_xy, start_yaw_rad, x);
      continue;
    }
    x << "    <body name=\"" << p.name << "\" " << pose << ">\n";
    if (p.kind == PropKind::kButton)
      ButtonMjcf(p, x);
    else
      DoorMjcf(p, x);
    x << "    </body>\n";
  }
  return x.str();
}

std::string SceneEqualityMjcf(const Scene& s, int magnet_link) {
  std::ostringstream x;
  for (const auto& p : s.props) {
    // body1 alone: welded to the world where the model puts it (its reference pose); stiff (a
    // 5 ms time constant: the box sagged 4 mm in 1 s at the default 20 ms, the sag goes with the
    // square of the time constant).
    if (p.kind == PropKind::kBox)
      x << "    <weld name=\"" << PropHandName(p) << "\" body1=\"" << PropBodyName(p)
        << "\" active=\"true\" solref=\"0.005 1\"/>\n";
    // The magnet and the hand attach the tool where it is when they switch on (the rule writes
    // the relative pose first); stiff as the box's hand.
    if (p.kind == PropKind::kTool) {
      if (magnet_link < 0)
        throw ConfigError(s.path + ": tool '" + p.name + "' needs a robot with a magnet (robot.magnet.link)");
      x << "    <weld name=\"" << PropMagnetName(p) << "\" body1=\"" << LinkBodyName(magnet_link) << "\" body2=\""
        << PropBodyName(p) << "\" active=\"false\" solref=\"0.005 1\"/>\n"
        << "    <weld name=\"" << PropHandName(p) << "\" body1=\"world\" body2=\"" << PropBodyName(p)
        << "\" active=\"false\" solref=\"0.005 1\"/>\n";
    }
  }
  return x.str();
}

}  // namespace delta::sim
