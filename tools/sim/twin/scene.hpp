#pragma once
// Props of the twin's world from a YAML scene file (`delta_sim --objects FILE`, config/scenes/):
// a push button on a wall and a sliding door, as in the paper's ground-manipulation experiments,
// a box held by a hand (the grasping flight's object, handed over by a person), and a tool lying
// on the floor that the robot's magnet picks up and hands to a person (the integrated transport).
// Each prop has a frame F: origin at its reference point (the button's face centre, the door
// handle's centre when closed), x its facing direction (out of the wall, towards the robot),
// z up. Poses are given in the world or, with `frame: start`, relative to the robot's start pose
// of the seed (as the lab puts the robot in front of the wall), so that a campaign over start
// poses meets the same task.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace delta::sim {

inline constexpr size_t kMaxProps = 4;  // msg::PropState's capacity (MAX_PROPS in system.idl)

enum class PropKind { kButton, kSlidingDoor, kBox, kTool };

struct PropSpec {
  PropKind kind = PropKind::kButton;
  std::string name;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // F's origin
  double facing_rad = 0.0;                               // F's x, about z
  // Button: a disc on a spring-loaded slide joint into the wall.
  double diameter_m = 0.05, thickness_m = 0.01, travel_m = 0.006, pressed_at_m = 0.003;
  double stiffness_Npm = 500.0, damping_Nspm = 2.0;
  // Sliding door: a panel on a slide joint along F's y (to the left of the facing direction,
  // `opens: left`, or to the right) with Coulomb friction and a stop at the opening.
  double opening_m = 0.5, friction_N = 7.0, door_damping_Nspm = 1.0, panel_mass_kg = 3.0;
  double handle_radius_m = 0.015, handle_length_m = 0.3, handle_protrusion_m = 0.05;
  // Sliding friction of the handle bar against the robot, which MuJoCo takes over the robot
  // frames' (their ground friction) by the bar's higher geom priority. The paper does not give
  // it; 1 is MuJoCo's default, the bar the door's push was tuned on. The push depends on it
  // (README, Manipulation, has the campaigns).
  double handle_friction = 1.0;
  double opens_sign = 1.0;  // +1: towards +y of F (left), -1: right
  // Box: a free body of `box_size_m` (x along F's x) centred on F's origin, with sponge on its
  // faces (soft contact, high friction), held there by a weld to the world (the hand) until the
  // hand lets go (Twin::SetEqualityActive on PropHandName).
  Eigen::Vector3d box_size_m{0.20, 0.15, 0.10};
  double box_mass_kg = 0.2, box_friction = 1.0, sponge_time_constant_s = 0.02;
  // Tool: a free body of `box_size_m` (default tool_size_m) with `box_mass_kg` and
  // `box_friction` lying on the floor (position_m: its centre), picked up by the robot's magnet
  // (robot.magnet.link) and taken by the person's hand at `hand_m` (F's frame as position_m)
  // when the magnet lets go within `hand_reach_m` of it; a ladder column stands beside the hand,
  // beyond it as seen from the start.
  static inline const Eigen::Vector3d tool_size_m{0.12, 0.04, 0.02};
  Eigen::Vector3d hand_m = Eigen::Vector3d::Zero();
  double hand_reach_m = 0.3;
};

struct Scene {
  std::string path;
  bool relative_to_start = false;
  std::vector<PropSpec> props;
};

// Throws ConfigError naming the file and the key for a missing or wrong value.
Scene LoadScene(const std::string& path);

// The props as MJCF bodies (inside <worldbody>), placed in the world: relative to the start pose
// (start_xy, start_yaw) when the scene says so. Names: <prop>_* bodies, <prop>_slide joints,
// <prop>_free for a box.
std::string SceneMjcf(const Scene& s, const Eigen::Vector2d& start_xy, double start_yaw_rad);
// Their equality constraints (inside <equality>): each box's hand, active at the start; each
// tool's magnet (to the body of `magnet_link`, 0-based; a tool without one is a ConfigError) and
// hand (to the world), inactive until the twin's magnet rule switches them (twin/magnet.hpp).
std::string SceneEqualityMjcf(const Scene& s, int magnet_link = -1);

// F's pose in the world.
Eigen::Vector3d PropOriginW(const Scene& s, const PropSpec& p, const Eigen::Vector2d& start_xy, double start_yaw_rad);
double PropFacingW(const Scene& s, const PropSpec& p, double start_yaw_rad);

// A free body: the box and the tool.
inline bool IsFreeProp(const PropSpec& p) { return p.kind == PropKind::kBox || p.kind == PropKind::kTool; }
inline std::string PropJointName(const PropSpec& p) { return p.name + (IsFreeProp(p) ? "_free" : "_slide"); }
inline std::string PropBodyName(const PropSpec& p) {
  return p.name + (p.kind == PropKind::kButton ? "_cap" : IsFreeProp(p) ? "_body" : "_panel");
}
inline std::string PropHandName(const PropSpec& p) { return p.name + "_hand"; }
inline std::string PropMagnetName(const PropSpec& p) { return p.name + "_magnet"; }
inline const char* PropKindName(PropKind k) {
  return k == PropKind::kButton ? "button"
         : k == PropKind::kBox  ? "box"
         : k == PropKind::kTool ? "tool"
                                : "sliding_door";
}
// A point given in F's frame of the scene (position_m's), in the world.
Eigen::Vector3d ScenePointW(const Scene& s, const Eigen::Vector3d& p, const Eigen::Vector2d& start_xy,
                            double start_yaw_rad);

}  // namespace delta::sim
