#pragma once
// The steps of the grasping flight (grasp_flight_scenario.cpp): the mission streams its own
// reference (minimum-jerk moves) and measures the CoG against it, and the box on link 1, from the
// hand's let-go until the steps are done.
#include <deque>
#include <string>
#include <utility>

#include "delta/model/robot_description.hpp"
#include "scenario/flight_run.hpp"
#include "scenario/reference_stream.hpp"

namespace delta::tools {

// The box the mission grasps: its scene (the scenario's own, or a copy in OUT with the mass
// asked for), and what the operator knows of it for the grasp request.
struct BoxObject {
  std::string scene;
  double mass_kg = 0.2, width_m = 0.15;  // width: its y, the squeezed side
};
// Throws ConfigError when the scene has no box.
BoxObject PrepareBox(const ScenarioOptions& opt, const std::string& out);

class GraspFlight {
 public:
  explicit GraspFlight(FlightRun& run);
  // The reference the supervisor holds after the take-off.
  void Start(const Reference& hover) { stream_.Start(hover); }
  void Hold(double seconds) { stream_.Hold(seconds); }
  // The reference from where it is to (p, yaw) in `seconds`, minimum-jerk, with its rates.
  void Move(const Eigen::Vector3d& p, double yaw, double seconds) { stream_.Move(p, yaw, seconds); }
  // The end links opened wider than the box; false with the reason.
  bool Open(std::string* why);
  // Turn, climb, fly over the box and come down on it so that the grasp centre is at its grip.
  bool Approach(std::string* why);
  // Grasp by the box's width with its mass through the supervisor, until the hand lets go.
  bool Grasp(const BoxObject& box, std::string* why);
  // The paper's transport after the release: an xy step back along the heading, then a yaw step.
  void Steps();

  double max_pos_err_m() const { return max_pos_err_; }
  double max_att_err_rad() const { return max_att_err_; }
  double max_slip_m() const { return max_slip_; }
  double max_turn_rad() const { return max_turn_; }
  // The thrust change of each rotor at the let-go (mean over 0.5-1 s after it minus over the
  // 0.5 s before): the paper saw links 1 and 3 rise and link 2 fall.
  Eigen::Vector3d release_thrust_change_N() const;
  // The object's mass from the thrust at hover (the paper's alternative to a known object): the
  // rise of the rotors' vertical thrust from the 0.5 s of free hover before the grasp to seconds
  // 1-3 after the let-go.
  double thrust_estimated_mass_kg() const;
  double held_at_s() const { return held_at_s_; }
  double released_at_s() const { return released_at_s_; }

 private:
  void Observe(double t);
  // Where the CoG has to be, and its yaw, for the grasp centre of the joints now to sit at the
  // box's grip point with the squeeze along the box's y.
  Reference GripPose(const msg::PropSample& box);

  FlightRun& run_;
  model::RobotDescription desc_;
  ReferenceStream stream_;
  bool measuring_ = false;
  double max_pos_err_ = 0.0, max_att_err_ = 0.0, max_slip_ = 0.0, max_turn_ = 0.0;
  double held_at_s_ = NAN, released_at_s_ = NAN;
  struct ThrustSample {
    double t_s;
    Eigen::Vector3d thrust_N;
    double lift_N;  // vertical
  };
  std::deque<ThrustSample> recent_;  // the last 0.5 s before the let-go
  // Their mean (thrusts, lift) over the last 0.5 s.
  std::pair<Eigen::Vector3d, double> RecentMean() const;
  Eigen::Vector3d before_N_ = Eigen::Vector3d::Constant(NAN), after_sum_N_ = Eigen::Vector3d::Zero();
  size_t after_n_ = 0;
  double lift_before_N_ = NAN, lift_after_sum_N_ = 0.0;
  size_t lift_after_n_ = 0;
};

}  // namespace delta::tools
