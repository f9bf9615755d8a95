#pragma once
// The door's push as the paper's door figure shows it (section V-C): per tick the end effector and
// the handle in the world's xy plane, the robot's heading, the yaw angular acceleration the ground
// allocator was asked for (the paper: "about 5 rad/s^2") and its torque, the force on the handle
// as the paper estimates it (from the thrusts, ManipulationMission::ExertedForceW) and as the twin
// measures it, and the door's travel and speed. Written to OUT/door_push.csv and plotted
// (tools/analysis/plot_scenario.py); over the push, the commanded yaw acceleration's median and
// peak, the estimate's median and its RMS error against the twin's force are metrics.
#include <fstream>
#include <string>

#include <Eigen/Core>

#include "delta/msg/messages.hpp"
#include "delta/runtime/stats.hpp"
#include "scenario/scenario_metrics.hpp"

namespace delta::tools {

class ManipulationMission;

class DoorPushLog {
 public:
  explicit DoorPushLog(const std::string& csv_path);
  // One tick of `mm`'s robot at the end effector `ee_W` (the caller has measured it this tick);
  // `pushing`: the yaw stick is the operator's push (the samples the metrics are over).
  void Add(double t_s, ManipulationMission& mm, const Eigen::Vector3d& ee_W, const msg::PropSample& door, bool pushing);
  // While pushing (NaN without a push): push_yaw_alpha_p50_radps2 and _max_radps2, of |the
  // commanded yaw acceleration|; push_force_est_p50_N, of |the estimated force|, and
  // push_force_est_err_rms_N, its error against the twin's contact force.
  void SetMetrics(Metrics& m) const;
  void Flush() { csv_.flush(); }

 private:
  std::ofstream csv_;
  runtime::SampleWindow alpha_{1 << 14};  // 160 s at 100 Hz: longer than the push's timeout
  runtime::SampleWindow force_est_{1 << 14};
  double err_sq_ = 0.0;
  size_t n_err_ = 0;
};

}  // namespace delta::tools
