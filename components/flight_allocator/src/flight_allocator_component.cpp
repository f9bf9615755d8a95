#include "delta/flight_allocator/flight_allocator_component.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "delta/components/allocation_messages.hpp"
#include "delta/components/allocator_ports.hpp"
#include "delta/components/state_shape.hpp"
#include "delta/control/flight_envelope.hpp"
#include "delta/model/end_effector.hpp"
#include "delta/model/grasp_geometry.hpp"
#include "delta/model/wrench_map.hpp"

namespace delta::flight_allocator {

using namespace std::chrono_literals;

namespace {

Eigen::Vector3d V3(const std::vector<double>& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }
Eigen::Quaterniond Q(const double* wxyz) { return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized(); }

}  // namespace

void FlightAllocatorComponent::Declare(runtime::Declarations& d) {
  const auto ports = components::DeclareAllocatorPorts(d, delta_msg_ALLOC_FLIGHT, msg::topic::kFlightCommand,
                                                       msg::topic::kFlightDiagnostics);
  state_ = ports.state;
  setpoint_ = ports.setpoint;
  command_ = ports.command;
  diagnostics_ = ports.diagnostics;
  mode_ = &d.Input<msg::ModeState>("mode", msg::topic::kModeState, {.required = false});
  robot_ =
      d.Parameter<std::string>("robot_description", DELTA_DEFAULT_ROBOT, {.description = "robot description YAML"});
  const control::FlightGains g = control::DefaultFlightGains();
  auto list = [](const Eigen::Vector3d& v) { return std::vector<double>{v.x(), v.y(), v.z()}; };
  const runtime::ParamOptions<std::vector<double>> gain{
      .min = 0.0, .max = 1000.0, .description = "PID gains x, y, z (or roll, pitch, yaw)", .dynamic = true, .size = 3};
  pos_p_ = d.Parameter("gains.position.p", list(g.position.p), gain);
  pos_i_ = d.Parameter("gains.position.i", list(g.position.i), gain);
  pos_d_ = d.Parameter("gains.position.d", list(g.position.d), gain);
  att_p_ = d.Parameter("gains.attitude.p", list(g.attitude.p), gain);
  att_i_ = d.Parameter("gains.attitude.i", list(g.attitude.i), gain);
  att_d_ = d.Parameter("gains.attitude.d", list(g.attitude.d), gain);
  d.Step("allocate", [this](const runtime::TickContext& c) { return Tick(c); },
         {.period = kWatchdog, .trigger_input = "state", .trigger_every = 2});
}

void FlightAllocatorComponent::LoadGains() {
  // Three values each: the parameters declare it (ParamOptions::size), so every list is checked
  // where it is written.
  gains_ = control::DefaultFlightGains();
  gains_.position.p = V3(pos_p_());
  gains_.position.i = V3(pos_i_());
  gains_.position.d = V3(pos_d_());
  gains_.attitude.p = V3(att_p_());
  gains_.attitude.i = V3(att_i_());
  gains_.attitude.d = V3(att_d_());
}

void FlightAllocatorComponent::Configure() {
  desc_ = std::make_unique<model::RobotDescription>(model::LoadRobotDescription(robot_()));
  kin_ = std::make_unique<model::Kinematics>(*desc_);
  kin_cmd_ = std::make_unique<model::Kinematics>(*desc_);
  allocator_ = std::make_unique<allocation::FlightAllocator>(desc_->link_count());
  envelope_.mech_lower_rad = desc_->vectoring.lower_rad;
  envelope_.mech_upper_rad = desc_->vectoring.upper_rad;
  LoadGains();
}

void FlightAllocatorComponent::OnParameterChanged(const std::string&) { LoadGains(); }

void FlightAllocatorComponent::ShapeKinematics(model::Kinematics& k, const Eigen::VectorXd& q,
                                               const Eigen::VectorXd& phi) const {
  model::ComputeKinematics(*desc_, k, q, phi);
  if (!mode_->has_value()) return;
  const msg::ModeState& m = mode_->value();
  if (m.grasp_state == delta_msg_GRASP_HELD && m.grasp_mass_kg > 0.0)
    model::AttachPointMass(k, m.grasp_mass_kg, model::GraspCentre(*desc_, k));
  // The tool on the magnet: it leaves the model the tick the magnet is switched off (the hand-over).
  if (m.magnet_on && m.magnet_mass_kg > 0.0 && desc_->magnet_link >= 0)
    model::AttachPointMass(k, m.magnet_mass_kg, model::MagnetPointC(*desc_, k));
}

runtime::StepStatus FlightAllocatorComponent::Tick(const runtime::TickContext& ctx) {
  const msg::RobotState& s = state_->value();
  Eigen::VectorXd q, phi;
  if (const std::string why = components::ShapeFromState(*desc_, s, q, phi); !why.empty())
    return runtime::StepStatus::Error(why);
  ShapeKinematics(*kin_, q, phi);
  control::FlightStateInput in;
  in.p_W = Eigen::Map<const Eigen::Vector3d>(s.p_WC_m);
  in.v_W = Eigen::Map<const Eigen::Vector3d>(s.v_WC_mps);
  in.R_WC = Q(s.q_WC).toRotationMatrix();
  in.w_C = Eigen::Map<const Eigen::Vector3d>(s.w_WC_C_radps);
  control::FlightReference ref;
  const bool flying = TakeReference(ctx, in, phi, ref);
  const bool integrate = flying && !setpoint_->value().hold_integrators;
  const double dt = ctx.IntervalS(kControlPeriod);
  bool lift_bounded = false;
  const allocation::Wrench w = controller_.Update(gains_, in, ref, kin_->mass_kg, kin_->I_C, desc_->gravity_mps2, dt,
                                                  integrate, envelope_.min_lift_fraction, &lift_bounded);
  model::RotorGeometry geometry = model::MakeRotorGeometry(*desc_, *kin_);
  geometry.phi_lower = desc_->vectoring.flight_lower_rad;
  geometry.phi_upper = desc_->vectoring.flight_upper_rad;
  const auto solve_start = std::chrono::steady_clock::now();
  allocation::AllocationResult r = allocator_->Solve(geometry, w);
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - solve_start).count();
  const std::string note = ApplyEnvelope(ctx, dt, geometry, in.R_WC, q, lift_bounded, r);
  PublishCommand(s, geometry, w, r, solve_us, note);
  // Said once per kind, not at 100 Hz.
  if (flying && ctx.log && !note.empty() && note != last_note_) ctx.log->warn("flight envelope: {}", note);
  last_note_ = note;
  std::string status =
      r.ok ? "" : std::string("allocation fallback: ") + allocation::StageName(r.stage) + ": " + r.reason;
  if (!note.empty()) {
    status += status.empty() ? "envelope: " : "; envelope: ";
    status += note;
  }
  if (late_intervals_ > 0) {
    status += (status.empty() ? "" : "; ") + std::to_string(late_intervals_) +
              " late interval(s): gimbal step bounded by the control period";
  }
  return runtime::StepStatus::Ok(status);
}

bool FlightAllocatorComponent::TakeReference(const runtime::TickContext& ctx, const control::FlightStateInput& in,
                                             const Eigen::VectorXd& phi, control::FlightReference& ref) {
  const bool flying = setpoint_->valid(ctx.now) && setpoint_->value().position_valid;
  if (flying) {
    const auto& sp = setpoint_->value();
    ref.p_W = Eigen::Map<const Eigen::Vector3d>(sp.p_WC_m);
    ref.v_W = Eigen::Map<const Eigen::Vector3d>(sp.v_WC_mps);
    ref.a_W = Eigen::Map<const Eigen::Vector3d>(sp.a_WC_mps2);
    ref.yaw = sp.yaw_valid ? sp.yaw_rad : 0.0;
    ref.yaw_rate = sp.yaw_valid ? sp.yaw_rate_ff_radps : 0.0;
    ref.yaw_acc = sp.yaw_valid ? sp.yaw_acc_ff_radps2 : 0.0;
  } else {
    // Not in control (no flight setpoint: on the ground, ground modes, or no supervisor). Nothing
    // is integrated, so that the floor's reaction never winds the integrators up; with a
    // ground-mode setpoint the current pose is tracked, so that a hand-over back to flight starts
    // from here; without any setpoint the first pose seen is held.
    if (!hold_ || setpoint_->valid(ctx.now)) {
      hold_ = control::FlightReference{};
      hold_->p_W = in.p_W;
      hold_->yaw = std::atan2(in.R_WC(1, 0), in.R_WC(0, 0));
    }
    controller_.Reset();
    ref = *hold_;
  }
  // Taking control: start from zero integrators and from the branch the gimbals are on.
  if (flying && !in_control_) {
    controller_.Reset();
    allocator_->SeedVectoring(phi);
    last_phi_cmd_ = phi;
  }
  if (!flying) {
    last_phi_cmd_ = phi;
    recovering_ = 0;
  }
  in_control_ = flying;
  return flying;
}

std::string FlightAllocatorComponent::ApplyEnvelope(const runtime::TickContext& ctx, double interval_s,
                                                    const model::RotorGeometry& geometry, const Eigen::Matrix3d& R_WC,
                                                    const Eigen::VectorXd& q, bool lift_bounded,
                                                    allocation::AllocationResult& r) {
  // The envelope: continuous vectoring at the gimbal rate, no rotor pushing the robot down.
  // The gimbal turns at its rate limit between two commands: over the interval since the last
  // one, at most the control period (a late tick does not license a larger step, and is counted
  // in the status; before the first command there is no interval and the period stands for it).
  if (interval_s > runtime::ToSeconds(kControlPeriod)) {
    if (late_intervals_++ == 0 && ctx.log) {
      ctx.log->warn("control interval {:.1f} ms (period {} ms): the gimbal step is bounded by the period",
                    interval_s * 1e3, std::chrono::duration_cast<std::chrono::milliseconds>(kControlPeriod).count());
    }
  }
  envelope_.max_vectoring_step_rad =
      desc_->vectoring.rate_limit_radps * std::min(interval_s, runtime::ToSeconds(kControlPeriod));
  Eigen::VectorXd phi_cmd;
  const unsigned step_mask = control::ContinueVectoring(r.phi, last_phi_cmd_, envelope_, phi_cmd);
  r.phi = phi_cmd;
  last_phi_cmd_ = phi_cmd;
  ShapeKinematics(*kin_cmd_, q, r.phi);
  const int n = desc_->link_count();
  std::vector<Eigen::Vector3d> dir_W(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    dir_W[k] = R_WC * kin_cmd_->R_CL[k] * model::RotorGeometry::Dir(geometry.tilt_rad[i], r.phi[i]);
  }
  const unsigned down_mask = control::RemoveDownwardThrust(dir_W, envelope_.max_downward_thrust_N, r.lambda);
  recovering_ |= down_mask;
  if (last_thrust_cmd_.size() != r.lambda.size()) last_thrust_cmd_ = Eigen::VectorXd::Zero(r.lambda.size());
  const unsigned returning =
      control::ReturnCutThrust(last_thrust_cmd_, envelope_.thrust_return_step_N, recovering_, r.lambda);
  last_thrust_cmd_ = r.lambda;
  return control::EnvelopeNote(lift_bounded, envelope_.min_lift_fraction, step_mask, envelope_.max_vectoring_step_rad,
                               down_mask, returning);
}

void FlightAllocatorComponent::PublishCommand(const msg::RobotState& s, const model::RotorGeometry& geometry,
                                              const allocation::Wrench& w, const allocation::AllocationResult& r,
                                              double solve_us, const std::string& note) {
  msg::ActuatorCommand c;
  msg::AllocatorDiagnostics dg;
  components::ToMessages(r, delta_msg_ALLOC_FLIGHT, s.header.sample_stamp_ns, solve_us, "", c, dg);
  std::snprintf(dg.envelope_note, sizeof dg.envelope_note, "%s", note.c_str());
  // Rotational columns of pinv(Q) at the commanded angles, for the board's own attitude terms
  // (kinematics at the commanded angles in a member: no per-tick copy of the model's buffers).
  model::ComputeWrenchMap(*desc_, *kin_cmd_, Q_cmd_);
  const auto torque_inv = model::TorqueAllocationInverse(Q_cmd_);
  for (int i = 0; i < desc_->link_count(); ++i) {
    for (int k = 0; k < 3; ++k) c.torque_allocation_inv[3 * i + k] = torque_inv(i, k);
  }
  c.torque_allocation_inv_valid = true;
  command_->Publish(c);
  const auto achieved = model::WrenchAtCog(geometry, r.lambda, r.phi);
  for (int k = 0; k < 6; ++k) {
    dg.target_wrench[k] = w[k];
    dg.achieved_wrench[k] = achieved[k];
  }
  diagnostics_->Publish(dg);
}

}  // namespace delta::flight_allocator
