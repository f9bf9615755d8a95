#pragma once
// Steps shared by the ground scenarios: arm lying on the ground and stand up; the rolling
// measurements (distance, speed, wheel angle rolled, energy) over a window of a run.
#include <string>

#include <Eigen/Core>

#include "scenario/flight_recorder.hpp"
#include "scenario/scenario_metrics.hpp"

namespace delta::tools {

// The options every ground scenario starts its session with (lockstep, bringup/sim_ground.yaml).
SessionOptions GroundSessionOptions(unsigned seed, bool linear_profile);

// Ready, arm, `stand`, and wait until the supervisor reports STANDING with the link plane vertical
// and the stand-up profile done (6 s); false with the reason.
bool ArmAndStand(ScenarioSession& s, FlightRecorder& rec, std::string* why);

// Accumulates a rolling run from the robot state: CoG path length and the wheel angle rolled
// (about the CoG frame's y, the wheel axis when standing). Power comes from the recorder, which
// records over the same window.
class RollingMeter {
 public:
  void Add(double t, const msg::RobotState& st);
  double distance_m() const { return distance_; }
  double seconds() const { return t_last_ - t_first_; }
  double speed_mps() const { return seconds() > 0 ? distance_ / seconds() : 0.0; }
  double rolled_rad() const { return rolled_; }
  Eigen::Vector2d position() const { return last_; }

 private:
  bool started_ = false;
  double t_first_ = 0, t_last_ = 0, distance_ = 0, rolled_ = 0;
  Eigen::Vector2d last_ = Eigen::Vector2d::Zero();
};

// Rolling metrics shared by roll_straight and roll_circle (roll error = the CoG-frame roll, i.e.
// the link plane's lean from the commanded vertical).
void RollingMetrics(const RollingMeter& m, double arc_radius_m, const TrackingStats& t, Metrics& out);

}  // namespace delta::tools
