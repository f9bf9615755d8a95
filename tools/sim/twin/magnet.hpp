#pragma once
// The end effector's magnet in the twin, standing in for the magnet's driver: switched by
// delta/magnet/command, it picks up a tool of the scene when it is on and its point (the end
// effector of the robot's magnet link, model::EndEffectorL) is within `reach_m` of the tool's
// surface and moving slower than `max_speed_mps` relative to it (the reference's S4 rule: 1 cm,
// 0.05 m/s), by a weld that keeps the pose they have then. Switched off, it lets go; within the
// person's reach of the hand the hand takes the tool (a weld to the world where it is, and the
// tool out of the robot's way), else the tool falls.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "delta/model/robot_description.hpp"
#include "twin/scene.hpp"
#include "twin/twin.hpp"

namespace delta::sim {

struct MagnetRule {
  double reach_m = 0.01, max_speed_mps = 0.05;
};

class Magnet {
 public:
  Magnet(const Twin& twin, const Scene& scene, const model::RobotDescription& d, const Eigen::Vector2d& start_xy,
         double start_yaw_rad, MagnetRule rule = {});
  void Command(bool on) { on_ = on; }
  bool on() const { return on_; }
  // One simulation step: what happened (attached, let go, taken by the hand), for the log.
  std::vector<std::string> Step(Twin& twin);
  // The magnet's point in the world and its distance to the surface of the tool `t`.
  Eigen::Vector3d PointW(const Twin& twin, size_t t) const;
  double Gap(const Twin& twin, size_t t) const;
  size_t tool_count() const { return tools_.size(); }

 private:
  struct Tool {
    std::string name, magnet, hand;
    int body = 0, link_body = 0;
    Eigen::Vector3d half_size = Eigen::Vector3d::Zero(), point_L = Eigen::Vector3d::Zero();
    Eigen::Vector3d hand_W = Eigen::Vector3d::Zero();
    double hand_reach_m = 0.0;
    Eigen::Vector3d last_rel_W = Eigen::Vector3d::Constant(NAN);  // the point's offset from the tool, last step
  };
  MagnetRule rule_;
  bool on_ = false;
  std::vector<Tool> tools_;
};

}  // namespace delta::sim
