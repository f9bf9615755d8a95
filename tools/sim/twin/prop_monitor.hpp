#pragma once
// What the scene's props are doing in the twin: how far each has moved on its slide (a box: from
// where its hand held it, and once the hand has let go, from where it sat on link 1 then: the
// grasp's slip), where its reference point is now, and how hard the robot presses on it
// (MuJoCo's contact forces between a robot body and the prop's moving body). A tool: how far it
// is from where it lay, whether the magnet or the hand holds it.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "twin/scene.hpp"
#include "twin/twin.hpp"

namespace delta::sim {

struct PropReading {
  std::string name;
  PropKind kind = PropKind::kButton;
  double travel_m = 0.0, velocity_mps = 0.0;
  double turn_rad = 0.0;  // a box let go: its rotation from its pose on link 1 at the let-go
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double facing_rad = 0.0;
  Eigen::Vector3d axis_W = Eigen::Vector3d::Zero();  // its slide's direction of travel
  double robot_force_N = 0.0;
  bool active = false;   // button pressed, door fully open, box let go by its hand, tool on the magnet
  bool in_hand = false;  // tool: taken by the person's hand
  Eigen::Vector3d hand_W = Eigen::Vector3d::Zero();  // tool: where the hand waits
};

class PropMonitor {
 public:
  // Throws std::runtime_error when the twin's model lacks a prop of the scene.
  PropMonitor(const Twin& twin, const Scene& scene, double start_yaw_rad);
  // A box's grip pose on link 1 is its pose at the last reading before its hand let go.
  std::vector<PropReading> Read(Twin& twin);

 private:
  struct Tracked {
    PropSpec spec;
    int qpos = 0, dof = 0, body = 0;
    double facing_rad = 0.0;
    Eigen::Vector3d start_W = Eigen::Vector3d::Zero();  // a box: where its hand holds it
    std::optional<Eigen::Isometry3d> grip_L1;           // a box: its pose in link 1's frame while held
    Eigen::Vector3d hand_W = Eigen::Vector3d::Zero();   // a tool: its hand's site
  };
  // The box's pose in link 1's frame now.
  Eigen::Isometry3d InLinkOne(Twin& twin, int body) const;
  std::vector<Tracked> props_;
  int link_one_ = -1;
};

}  // namespace delta::sim
