#pragma once
// The door's push as the paper's door figure shows it (section V-C): per tick the end effector and
// the handle in the world's xy plane, the robot's heading, the yaw angular acceleration the ground
// allocator was asked for (the paper: "about 5 rad/s^2") and its torque, and the handle's force,
// travel and speed (the twin measures the force where the paper estimates it from the thrusts).
// Written to OUT/door_push.csv and plotted (tools/analysis/plot_scenario.py); the commanded yaw
// acceleration's median and peak over the push are metrics.
#include <fstream>
#include <string>

#include <Eigen/Core>

#include "delta/msg/messages.hpp"
#include "delta/runtime/stats.hpp"
#include "scenario/scenario_metrics.hpp"

namespace delta::tools {

class DoorPushLog {
 public:
  explicit DoorPushLog(const std::string& csv_path);
  // One tick; `pushing`: the yaw stick is the operator's push (the samples the metrics are over).
  void Add(double t_s, const Eigen::Vector3d& ee_W, double heading_rad, const msg::AllocatorDiagnostics& ground,
           const msg::PropSample& door, bool pushing);
  // push_yaw_alpha_p50_radps2 and push_yaw_alpha_max_radps2: of |the commanded yaw acceleration|
  // while pushing (NaN without a push).
  void SetMetrics(Metrics& m) const;
  void Flush() { csv_.flush(); }

 private:
  std::ofstream csv_;
  runtime::SampleWindow alpha_{1 << 14};  // 160 s at 100 Hz: longer than the push's timeout
};

}  // namespace delta::tools
