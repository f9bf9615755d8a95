#pragma once
// What a mission's flight envelope looked like from outside the stack, on the streams a scenario
// receives (mode state, robot state, board commands): take-off overshoot and time, landing and
// touchdown-to-disarm times, the largest downward world component of any rotor's commanded
// thrust while flying, the largest step of a commanded vectoring angle. Maxima over every
// take-off and landing of the run.
#include <memory>

#include <Eigen/Core>

#include "delta/model/kinematics.hpp"
#include "delta/model/robot_description.hpp"
#include "delta/msg/messages.hpp"

namespace delta::tools {

struct EnvelopeStats {
  int takeoffs = 0, landings = 0;
  double takeoff_overshoot_m = NAN;    // max(CoG z - take-off target) from TAKEOFF to 3 s into HOVER
  double takeoff_time_s = NAN;         // TAKEOFF to within 0.05 m of the take-off height
  double landing_time_s = NAN;         // LAND to touchdown (STOP)
  double touchdown_to_disarm_s = NAN;  // STOP to ARM_OFF
  double max_downward_thrust_N = 0.0;  // while the flight allocator drives the board
  double max_vectoring_step_rad = 0.0;
};

class EnvelopeMonitor {
 public:
  // `takeoff_height_m`: the supervisor's take-off height (the target is the CoG's z at TAKEOFF
  // plus this).
  EnvelopeMonitor(const model::RobotDescription& d, double takeoff_height_m);
  void OnMode(double t_s, const msg::ModeState& m);
  void OnState(double t_s, const msg::RobotState& s);
  void OnBoardCommand(const msg::ActuatorCommand& c);
  const EnvelopeStats& stats() const { return stats_; }

 private:
  static void Max(double& into, double v) { into = std::isnan(into) ? v : std::max(into, v); }
  const model::RobotDescription& desc_;
  std::unique_ptr<model::Kinematics> kin_;
  double takeoff_height_m_;
  EnvelopeStats stats_;
  delta_msg_FlightState state_ = delta_msg_FS_ARM_OFF;
  double state_since_s_ = 0.0;
  double takeoff_target_z_ = NAN, takeoff_t0_ = NAN, hover_t0_ = NAN;
  bool takeoff_reached_ = false;
  double land_t0_ = NAN, stop_t0_ = NAN;
  msg::RobotState last_state_{};
  bool have_state_ = false;
  msg::ActuatorCommand last_cmd_{};
  bool have_cmd_ = false;
};

}  // namespace delta::tools
