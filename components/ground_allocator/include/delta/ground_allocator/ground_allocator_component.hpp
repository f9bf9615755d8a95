#pragma once
// Ground allocator component: attitude control with the robot on its contact frames. Per tick:
// the ground attitude law on the error in the CoG frame of the commanded baselink roll/pitch,
// the current shape's kinematics and contact point {c0} in the CoG frame of the measured
// roll/pitch (gravity-aligned; allocation_frame.hpp), the torque with the inertia about {c0}, and the
// ground allocation (fast
// SQP -> SLSQP (ii) -> last good) with the friction pyramid at the controller's mu, no lift-off,
// joint-torque and thrust limits, the vectoring-change penalty and, in VERTICAL_STATE
// (| pi/2 - |roll_b| | < 0.2 rad), 0 < phi_i < pi.
//
// inputs:  state (delta/robot_state, required, 100 ms), setpoint (delta/setpoint: baselink rpy,
//          rates, accelerations; optional, 1 s)
// outputs: command (delta/ground/command; safe value = zero thrust), diagnostics (delta/ground/diagnostics)
// params:  robot_description, gains.attitude.{p,i,d} (dynamic; defaults: the original
//          standing_controller), gains.manipulation.attitude.i, weights.{thrust,torque,phi},
//          vertical.threshold_rad, vertical.hysteresis_rad, manipulation.{outward_rotors,
//          transit_gate_sharpness, spin_unwind_radps}
// Entering and leaving MANIPULATION the integral is rescaled to its gains (no step).
// Without a setpoint it holds the baselink attitude of its first valid state. While a flight
// setpoint is current it idles: no command, diagnostics with stage NONE and the reason; it starts
// afresh on the ground (the attitude held is then the first one after the flight).
#include <memory>
#include <optional>

#include "delta/allocation/ground_allocation.hpp"
#include "delta/control/ground_attitude_control.hpp"
#include "delta/control/outward_range.hpp"
#include "delta/control/vectoring_state.hpp"
#include "delta/model/kinematics.hpp"
#include "delta/runtime/component.hpp"

namespace delta::ground_allocator {

class GroundAllocatorComponent final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;
  void Configure() override;
  void OnParameterChanged(const std::string& name) override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  void LoadGains();
  // The attitude integral across the MANIPULATION switch and while the robot spins the way it pushes.
  void AdaptIntegral(bool manipulating, const Eigen::Vector3d& w_C);
  // A current flight setpoint (a position, no baselink reference): the flight allocator drives.
  bool FlightHasTheRobot(runtime::Time now) const;
  // In flight: no command, the diagnostics say why; the controller's state is dropped once.
  runtime::StepStatus Idle(const msg::RobotState& s);
  // Every second robot state of the 200 Hz IMU chain: control at 100 Hz. The watchdog keeps the
  // safe value going when the estimator stops (well above the period, so that it never races the
  // next sample).
  static constexpr runtime::Duration kControlPeriod = std::chrono::milliseconds(10);
  static constexpr runtime::Duration kWatchdog = std::chrono::milliseconds(50);
  static constexpr double kSpinBleed = 0.9;  // the yaw integral's share kept per tick while spinning
  // The supervisor sends a setpoint every 10 ms while it flies: one older than this means it stopped
  // (landed), although the port keeps it valid for 1 s.
  static constexpr runtime::Duration kFlightSetpointAge = std::chrono::milliseconds(50);
  static constexpr const char* kIdleReason = "idle: the flight allocator has the robot (flight setpoint)";

  runtime::InputPort<msg::RobotState>* state_ = nullptr;
  runtime::InputPort<msg::PoseSetpoint>* setpoint_ = nullptr;
  runtime::OutputPort<msg::ActuatorCommand>* command_ = nullptr;
  runtime::OutputPort<msg::AllocatorDiagnostics>* diagnostics_ = nullptr;
  runtime::Param<std::string> robot_;
  runtime::Param<std::vector<double>> att_p_, att_i_, att_d_, manip_i_;
  runtime::Param<double> w_thrust_, w_torque_, w_phi_, vertical_threshold_, vertical_hysteresis_, transit_sharpness_,
      spin_unwind_;
  runtime::Param<bool> manipulation_outward_;

  std::unique_ptr<model::RobotDescription> desc_;
  std::unique_ptr<model::Kinematics> kin_;
  std::unique_ptr<control::VectoringStateSwitch> vertical_;
  control::PidGains gains_, manip_gains_;
  // What one stay on the ground builds up; back on the ground after a flight it starts afresh.
  struct Episode {
    std::unique_ptr<allocation::GroundAllocator> allocator;  // its warm start and last good command
    control::GroundAttitudeController controller;
    std::optional<Eigen::Vector3d> hold_rpy;  // held without a setpoint: the first attitude
    Eigen::VectorXd last_lambda;              // the allocation's warm start
    control::OutwardRange outward{};
    bool was_manipulating = false;
    bool eased = false;  // the last command met only part of the demanded torque
  };
  Episode ep_;
  bool idle_ = false;
};

}  // namespace delta::ground_allocator
