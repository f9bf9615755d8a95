#pragma once
// Flight allocator component: the paper's position and attitude PID and the nonlinear allocation
// (fast exact solver -> SLSQP -> linear -> last good), at 100 Hz by default.
//
// inputs:  state (delta/robot_state, required, 100 ms), setpoint (delta/setpoint, optional, 1 s),
//          mode (delta/mode/state, optional: an object the grasp holds, with its mass, joins the
//          control model as a point mass between the end links, model::AttachPointMass; a tool on
//          the magnet, with the mass given, as a point mass at the magnet's point)
// outputs: command (delta/flight/command: thrusts, vectoring, allocation inverse; safe value =
//          zero thrust), diagnostics (delta/flight/diagnostics)
// params:  robot_description, gains.position.{p,i,d}, gains.attitude.{p,i,d} (dynamic)
// Without a setpoint it holds the position and yaw of its first valid state; with a setpoint that
// carries no position (ground modes) it tracks the current pose; in both its integrators stay at
// zero (and while the setpoint says hold_integrators). The flight envelope (flight_envelope.hpp)
// acts on every command: lift at least 10 % of the weight, vectoring on the branch the gimbals
// are on and within the flight range of the description, stepped at the gimbal rate limit, no
// rotor pushing down (its thrust then returns at 1 N per command); what acted is in the
// diagnostics' envelope_note.
#include <memory>
#include <optional>

#include "delta/allocation/flight_allocation.hpp"
#include "delta/control/flight_control.hpp"
#include "delta/control/flight_envelope.hpp"
#include "delta/model/kinematics.hpp"
#include "delta/model/wrench_map.hpp"
#include "delta/runtime/component.hpp"

namespace delta::flight_allocator {

class FlightAllocatorComponent final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;
  void Configure() override;
  void OnParameterChanged(const std::string& name) override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  // The setpoint's reference when flying (returns true), else the held pose; resets on hand-overs.
  bool TakeReference(const runtime::TickContext& ctx, const control::FlightStateInput& in, const Eigen::VectorXd& phi,
                     control::FlightReference& ref);
  // The flight envelope on the allocation `r`; returns what acted (EnvelopeNote).
  // `interval_s`: since the previous command (the control period on the first).
  std::string ApplyEnvelope(const runtime::TickContext& ctx, double interval_s, const model::RotorGeometry& geometry,
                            const Eigen::Matrix3d& R_WC, const Eigen::VectorXd& q, bool lift_bounded,
                            allocation::AllocationResult& r);
  void PublishCommand(const msg::RobotState& s, const model::RotorGeometry& geometry, const allocation::Wrench& w,
                      const allocation::AllocationResult& r, double solve_us, const std::string& note);
  void LoadGains();
  // Every second robot state of the 200 Hz IMU chain: control at 100 Hz. The watchdog keeps the
  // safe value going when the estimator stops (well above the period, so that it never races the
  // next sample).
  static constexpr runtime::Duration kControlPeriod = std::chrono::milliseconds(10);
  static constexpr runtime::Duration kWatchdog = std::chrono::milliseconds(50);

  runtime::InputPort<msg::RobotState>* state_ = nullptr;
  runtime::InputPort<msg::PoseSetpoint>* setpoint_ = nullptr;
  runtime::InputPort<msg::ModeState>* mode_ = nullptr;
  runtime::OutputPort<msg::ActuatorCommand>* command_ = nullptr;
  runtime::OutputPort<msg::AllocatorDiagnostics>* diagnostics_ = nullptr;
  runtime::Param<std::string> robot_;
  runtime::Param<std::vector<double>> pos_p_, pos_i_, pos_d_, att_p_, att_i_, att_d_;

  std::unique_ptr<model::RobotDescription> desc_;
  std::unique_ptr<model::Kinematics> kin_, kin_cmd_;  // measured angles; commanded angles
  // The shape's kinematics for (q, phi) into `k`, with the held object when the grasp holds one.
  void ShapeKinematics(model::Kinematics& k, const Eigen::VectorXd& q, const Eigen::VectorXd& phi) const;
  model::WrenchMap Q_cmd_;
  std::unique_ptr<allocation::FlightAllocator> allocator_;
  control::FlightController controller_;
  control::FlightGains gains_;
  std::optional<control::FlightReference> hold_;
  control::EnvelopeLimits envelope_;
  bool in_control_ = false;       // a flight setpoint was valid on the previous tick
  Eigen::VectorXd last_phi_cmd_;  // the vectoring command continues from here
  Eigen::VectorXd last_thrust_cmd_;
  unsigned recovering_ = 0;  // rotors whose thrust returns after a downward cut
  std::string last_note_;
  uint64_t late_intervals_ = 0;  // ticks later than the control period
};

}  // namespace delta::flight_allocator
