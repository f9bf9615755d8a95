#include "delta/ground_allocator/ground_allocator_component.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>

#include "delta/components/allocation_messages.hpp"
#include "delta/components/allocator_ports.hpp"
#include "delta/components/state_shape.hpp"
#include "delta/control/allocation_frame.hpp"
#include "delta/control/transit_gate.hpp"
#include "delta/model/contact.hpp"

namespace delta::ground_allocator {

using namespace std::chrono_literals;

namespace {

Eigen::Vector3d V3(const std::vector<double>& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// The vectoring state in front of the stage's reason, with the rotors held back in transit.
std::string StatePrefix(bool vertical, bool widened, bool returning, unsigned in_transit) {
  std::string s = !vertical   ? "[STANDING"
                  : widened   ? "[VERTICAL, rotors widened inward"
                  : returning ? "[VERTICAL, rotors returning outward"
                              : "[VERTICAL";
  if (in_transit != 0) s.append("; in transit:");
  for (int i = 0; i < 32; ++i) {
    if ((in_transit >> i) & 1u) s.append(" ").append(std::to_string(i + 1));
  }
  s.append("] ");
  return s;
}

}  // namespace

void GroundAllocatorComponent::Declare(runtime::Declarations& d) {
  const auto ports = components::DeclareAllocatorPorts(d, delta_msg_ALLOC_GROUND, msg::topic::kGroundCommand,
                                                       msg::topic::kGroundDiagnostics);
  state_ = ports.state;
  setpoint_ = ports.setpoint;
  command_ = ports.command;
  diagnostics_ = ports.diagnostics;
  robot_ =
      d.Parameter<std::string>("robot_description", DELTA_DEFAULT_ROBOT, {.description = "robot description YAML"});
  const runtime::ParamOptions<std::vector<double>> gain{
      .min = 0.0, .max = 1000.0, .description = "attitude PID gains roll, pitch, yaw", .dynamic = true, .size = 3};
  // The original platform's standing_controller (original-platform.md section 1.5) for roll and
  // pitch. Yaw 8/0/4 instead of its 2/0/1: steering while rolling (roll_circle), 2/0/1 left a
  // periodic yaw error of +-0.6 rad as the rotors pass the contact and a path error of 0.45 m in
  // the twin; 8/0/4 gives 0.10 m (the paper: 0.2 m).
  att_p_ = d.Parameter("gains.attitude.p", std::vector<double>{5.0, 6.0, 8.0}, gain);
  att_i_ = d.Parameter("gains.attitude.i", std::vector<double>{0.1, 0.0, 0.0}, gain);
  att_d_ = d.Parameter("gains.attitude.d", std::vector<double>{8.0, 4.0, 4.0}, gain);
  // In MANIPULATION. Pushing with the end effector (the door: the force comes from turning the
  // whole robot) the reaction has to be integrated out: with P alone and a bounded heading lead
  // the handle saw 0.6 N of the 7 N it needs (door_open in the twin), with a yaw integral of 6 it
  // builds up to the breakaway. The same push at the handle's height (0.75 m) rolls the links'
  // plane over: P alone let it lean 0.37 rad, a roll integral of 6 holds it within 0.1 rad.
  // Reaching and pressing (button_push) do better without them (12 of 12 seeds against 9), so
  // they are the task's choice (door_open sets [6, 0, 6]).
  manip_i_ = d.Parameter("gains.manipulation.attitude.i", std::vector<double>{0.1, 0.0, 0.0}, gain);
  w_thrust_ = d.Parameter<double>("weights.thrust", 1.0,
                                  {.min = 0.0, .max = 100.0, .description = "cost weight of sum lambda^2"});
  w_torque_ = d.Parameter<double>("weights.torque", 6.0,
                                  {.min = 0.0, .max = 100.0, .description = "cost weight of sum tau_joint^2"});
  w_phi_ = d.Parameter<double>("weights.phi", 3.0,
                               {.min = 0.0, .max = 100.0, .description = "cost weight of the vectoring change"});
  vertical_threshold_ = d.Parameter<double>("vertical.threshold_rad", 0.2,
                                            {.unit = "rad", .min = 0.01, .max = 1.0, .description = "phi_alpha"});
  vertical_hysteresis_ = d.Parameter<double>(
      "vertical.hysteresis_rad", 0.02, {.unit = "rad", .min = 0.0, .max = 0.5, .description = "switch-back margin"});
  // The paper keeps every rotor facing outward near vertical (its eq. rolling_gimbal_range: no
  // 180 deg swings of the vectoring while rolling, no cable wound up). The reaching shapes of the
  // whole-body IK hold only with a rotor turned inward (the top link's, pressing the robot onto
  // its contact): in MANIPULATION the range is widened inward on the gimbal's winding
  // (control::OutwardRange), which the warm-started allocation uses gradually as the links open.
  manipulation_outward_ = d.Parameter<bool>(
      "manipulation.outward_rotors", false,
      {.description = "in MANIPULATION too, every rotor faces outward near vertical (the rolling constraint)"});
  // While the rotors are widened, a rotor whose gimbal is still turning to its commanded angle
  // gets cos(error)^sharpness of its thrust (control/transit_gate.hpp says why). door_open over
  // seeds 1-24: 8 opened and stood without it, 16 with 10.
  transit_sharpness_ = d.Parameter<double>(
      "manipulation.transit_gate_sharpness", 10.0,
      {.min = 0.0, .max = 100.0, .description = "thrust share cos(gimbal error)^this while widened; 0: no gate"});
  spin_unwind_ = d.Parameter<double>(
      "manipulation.spin_unwind_radps", 0.8,
      {.unit = "rad/s",
       .min = 0.0,
       .max = 10.0,
       .description = "in MANIPULATION, yawing faster than this the way the yaw integral pushes bleeds it; 0: off",
       .dynamic = true});
  d.Step("allocate", [this](const runtime::TickContext& c) { return Tick(c); },
         {.period = kWatchdog, .trigger_input = "state", .trigger_every = 2});
}

void GroundAllocatorComponent::LoadGains() {
  // Three values each: the parameters declare it (ParamOptions::size).
  gains_ = control::PidGains{};
  gains_.p = V3(att_p_());
  gains_.i = V3(att_i_());
  gains_.d = V3(att_d_());
  gains_.i_limit = Eigen::Vector3d::Constant(20.0);
  gains_.out_limit = Eigen::Vector3d::Constant(50.0);
  manip_gains_ = gains_;
  manip_gains_.i = V3(manip_i_());
}

void GroundAllocatorComponent::Configure() {
  desc_ = std::make_unique<model::RobotDescription>(model::LoadRobotDescription(robot_()));
  kin_ = std::make_unique<model::Kinematics>(*desc_);
  ep_.allocator = std::make_unique<allocation::GroundAllocator>(desc_->link_count());
  if (vertical_hysteresis_() >= vertical_threshold_()) {
    throw runtime::ConfigError("ground_allocator: vertical.hysteresis_rad must be below vertical.threshold_rad");
  }
  vertical_ = std::make_unique<control::VectoringStateSwitch>(
      control::VectoringStateParams{vertical_threshold_(), vertical_hysteresis_()});
  LoadGains();
}

void GroundAllocatorComponent::OnParameterChanged(const std::string&) { LoadGains(); }

void GroundAllocatorComponent::AdaptIntegral(bool manipulating, const Eigen::Vector3d& w_C) {
  if (manipulating != ep_.was_manipulating) {
    // Bumpless: entering MANIPULATION door_open's roll integral gain goes 0.1 -> 6, and the
    // state built over the stand-up and the roll came out 60 times over as a roll kick (4 rad/s^2)
    // that tipped seeds 13, 14 and 19 in their first turn.
    ep_.controller.RescaleIntegral(manipulating ? gains_ : manip_gains_, manipulating ? manip_gains_ : gains_);
    ep_.was_manipulating = manipulating;
  }
  // A robot yawing fast the way its yaw integral pushes has lost what the integral was built
  // against (door_open: the end link slipped off the handle at the door's stop, and the push that
  // moved the door spun the robot over, seeds 1, 34, 44, 45): the integral is bled off.
  if (manipulating && spin_unwind_() > 0.0 && std::abs(w_C.z()) > spin_unwind_() &&
      w_C.z() * ep_.controller.IntegralAxis(2) > 0.0)
    ep_.controller.ScaleIntegralAxis(2, kSpinBleed);
}

bool GroundAllocatorComponent::FlightHasTheRobot(runtime::Time now) const {
  if (!setpoint_->valid(now) || setpoint_->age(now) > kFlightSetpointAge) return false;
  const msg::PoseSetpoint& sp = setpoint_->value();
  return sp.position_valid && !sp.baselink_rpy_valid;
}

runtime::StepStatus GroundAllocatorComponent::Idle(const msg::RobotState& s) {
  // In the air there is no contact for the problem to hold: solving anyway ran a chain that failed
  // down to its last good command at about 1 ms a tick (transport seed 3). Back on the ground the
  // allocator starts afresh: from the attitude it lands in, without the integral, the warm start
  // or the last good command of before the flight.
  if (!idle_) {
    ep_ = Episode{};
    ep_.allocator = std::make_unique<allocation::GroundAllocator>(desc_->link_count());
    idle_ = true;
  }
  msg::AllocatorDiagnostics dg{};
  dg.header.sample_stamp_ns = s.header.sample_stamp_ns;
  dg.allocator = delta_msg_ALLOC_GROUND;
  dg.stage = delta_msg_STAGE_NONE;
  std::snprintf(dg.stage_reason, sizeof dg.stage_reason, "%s", kIdleReason);
  diagnostics_->Publish(dg);
  return runtime::StepStatus::Ok(kIdleReason);
}

runtime::StepStatus GroundAllocatorComponent::Tick(const runtime::TickContext& ctx) {
  const msg::RobotState& s = state_->value();
  if (FlightHasTheRobot(ctx.now)) return Idle(s);
  idle_ = false;
  Eigen::VectorXd q, phi;
  if (const std::string why = components::ShapeFromState(*desc_, s, q, phi); !why.empty())
    return runtime::StepStatus::Error(why);
  const int n = desc_->link_count();
  // Baselink attitude target (and feed-forward) from the setpoint, else held from the first state.
  Eigen::Vector3d rpy_des, rate = Eigen::Vector3d::Zero(), acc = Eigen::Vector3d::Zero();
  bool manipulating = false;
  if (setpoint_->valid(ctx.now) && setpoint_->value().baselink_rpy_valid) {
    const auto& sp = setpoint_->value();
    manipulating = sp.manipulating;
    rpy_des = Eigen::Map<const Eigen::Vector3d>(sp.rpy_WB_rad);
    rate = Eigen::Map<const Eigen::Vector3d>(sp.rpy_rate_WB_radps);
    acc = Eigen::Map<const Eigen::Vector3d>(sp.rpy_acc_WB_radps2);
  } else {
    if (!ep_.hold_rpy) ep_.hold_rpy = Eigen::Map<const Eigen::Vector3d>(s.rpy_WB_rad);
    rpy_des = *ep_.hold_rpy;
  }
  // Attitude error in the commanded CoG frame (level when the baselink is on target).
  const Eigen::Matrix3d R_CB_des = model::RotationFromRpy(rpy_des.x(), rpy_des.y(), 0.0);
  const Eigen::Matrix3d R_WB =
      Eigen::Quaterniond(s.q_WB[0], s.q_WB[1], s.q_WB[2], s.q_WB[3]).normalized().toRotationMatrix();
  const Eigen::Matrix3d R_WC_des = R_WB * R_CB_des.transpose();
  control::GroundAttitudeReference ref;
  ref.yaw = rpy_des.z();
  // Roll about the baselink x axis (unchanged by R_CB's roll), pitch about the CoG y, yaw about z.
  ref.w_C = R_CB_des * Eigen::Vector3d(rate.x(), 0, 0) + Eigen::Vector3d(0, rate.y(), rate.z());
  ref.wdot_C = R_CB_des * Eigen::Vector3d(acc.x(), 0, 0) + Eigen::Vector3d(0, acc.y(), acc.z());
  const Eigen::Vector3d w_Cdes =
      Eigen::Map<const Eigen::Vector3d>(s.w_WC_C_radps);  // the estimator's frame: the commanded one
  const double dt = ctx.IntervalS(kControlPeriod);
  AdaptIntegral(manipulating, w_Cdes);
  const Eigen::Vector3d alpha_Cdes =
      ep_.controller.AngularAcceleration(manipulating ? manip_gains_ : gains_, R_WC_des, w_Cdes, ref, dt, !ep_.eased);
  // Allocation in the CoG frame of the measured attitude (see allocation_frame.hpp).
  model::ComputeKinematics(*desc_, *kin_, q, phi, control::AllocationFrame(R_WB, rpy_des.z(), rpy_des.x(), rate.x()));
  const model::ContactPoint contact = model::ComputeContactPoint(*desc_, *kin_);
  if (!contact.valid)
    return runtime::StepStatus::Error("no ground contact point for this shape (the frames do not reach below the CoG)");
  const Eigen::Matrix3d R_meas_des = kin_->R_CB * R_CB_des.transpose();
  const Eigen::Matrix3d I_cp = control::InertiaAboutContact(kin_->I_C, kin_->mass_kg, contact.p_C);
  const Eigen::Vector3d tau_des = control::PivotTorque(I_cp, R_meas_des * alpha_Cdes, R_meas_des * w_Cdes);
  // On the link plane's tilt (the baselink roll at zero pitch), free of the Euler singularity.
  const bool vertical = vertical_->Update(control::PlaneTilt(R_WB)) == control::VectoringState::kVertical;
  Eigen::VectorXd lower, upper;
  const bool widened = manipulating && !manipulation_outward_();
  if (vertical) ep_.outward.Update(widened, phi, dt, lower, upper);
  allocation::GroundProblem problem = allocation::MakeGroundProblem(
      *desc_, *kin_, contact, tau_des, phi, allocation::GroundWeights{w_thrust_(), w_torque_(), w_phi_()}, vertical);
  problem.vertical_lower = lower;
  problem.vertical_upper = upper;
  if (ep_.last_lambda.size() != n)
    ep_.last_lambda = Eigen::VectorXd::Constant(n, kin_->mass_kg * desc_->gravity_mps2 / (2.0 * n));
  const auto t0 = std::chrono::steady_clock::now();
  allocation::AllocationResult r = ep_.allocator->Solve(problem, ep_.last_lambda, phi);
  const double solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  const allocation::GroundCheck check = allocation::CheckGroundSolution(problem, r.lambda, r.phi);
  if (r.ok) ep_.last_lambda = r.lambda;  // the warm start: the allocation, not the gated command
  // Conditional integration: while the command meets only part of the torque, the integral would
  // wind up against the limits.
  ep_.eased = r.ok && r.stage == allocation::Stage::kEased;
  const unsigned in_transit = widened ? control::GateThrustInTransit(r.phi, phi, transit_sharpness_(), r.lambda) : 0u;
  msg::ActuatorCommand c;
  msg::AllocatorDiagnostics dg;
  components::ToMessages(r, delta_msg_ALLOC_GROUND, s.header.sample_stamp_ns, solve_us,
                         StatePrefix(vertical, widened, ep_.outward.returning(), in_transit), c, dg);
  command_->Publish(c);
  for (int k = 0; k < 3; ++k) {
    dg.target_wrench[3 + k] = tau_des[k];
    dg.target_alpha_C[k] = alpha_Cdes[k];
  }
  dg.residual_norm = check.moment_residual;  // against the exact model, with the implied contact force
  dg.friction_ratio = check.friction_ratio;
  dg.friction_mu = problem.mu;
  dg.max_violation = check.max_violation;
  diagnostics_->Publish(dg);
  if (ep_.eased) return runtime::StepStatus::Ok("torque eased: " + r.reason);
  return r.ok ? runtime::StepStatus::Ok(vertical ? "VERTICAL_STATE" : "STANDING_STATE")
              : runtime::StepStatus::Ok(std::string("allocation fallback: ") + allocation::StageName(r.stage) + ": " +
                                        r.reason);
}

}  // namespace delta::ground_allocator
