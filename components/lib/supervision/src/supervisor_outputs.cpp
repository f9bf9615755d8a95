// The supervisor core's outputs: the board command, the reference and the mode state.
#include <cstdio>

#include "delta/msg/reflect.hpp"
#include "delta/supervision/supervisor.hpp"

namespace delta::supervision {

std::optional<msg::ActuatorCommand> Supervisor::BoardCommand(const Tick& k) {
  // Idle-armed on the ground, the allocator's numbers in flight, nothing while force landing (the
  // stale stream makes the bridge send FORCE_LANDING), disarmed otherwise.
  if (sm_.state() == delta_msg_FS_FORCE_LANDING) return std::nullopt;
  const SupervisorFrame& f = k.f;
  const bool in_flight = flying();
  msg::ActuatorCommand c{};
  const bool on_ground_control = gm_.mode() != delta_msg_GM_FLYING && f.ground.value.has_value();
  if (in_flight && f.flight.value) {
    c = *f.flight.value;
    for (int i = 0; i < c.rotor_count; ++i) c.thrust_N[i] *= sm_.thrust_scale();
  } else if (on_ground_control) {
    c = *f.ground.value;
    for (int i = 0; i < c.rotor_count; ++i) c.thrust_N[i] *= gm_.thrust_scale(k.f.now);
  }
  c.rotor_count = c.rotor_count ? c.rotor_count : static_cast<uint8_t>(desc_.link_count());
  c.armed = sm_.motors_armed();
  c.allocator = in_flight ? delta_msg_ALLOC_FLIGHT
                          : (on_ground_control ? delta_msg_ALLOC_GROUND : delta_msg_ALLOC_SUPERVISOR_SAFE);
  if (!in_flight && !on_ground_control) {
    for (auto& th : c.thrust_N) th = 0.0;
  }
  c.joint_targets_valid = !joint_targets_.empty();
  c.joint_count = static_cast<uint8_t>(joint_targets_.size());
  for (size_t j = 0; j < joint_targets_.size(); ++j) c.joint_target_rad[j] = joint_targets_[j];
  c.header.sample_stamp_ns = in_flight || on_ground_control ? c.header.sample_stamp_ns : f.now.ns;
  blend_.Apply(k.f.now, c);
  return c;
}

std::optional<msg::PoseSetpoint> Supervisor::Setpoint(const Tick& k) {
  msg::PoseSetpoint sp{};
  sp.header.sample_stamp_ns = k.f.now.ns;
  if (gm_.mode() != delta_msg_GM_FLYING && k.f.state.value) {
    const BaselinkReference ref = gm_.Update(k.f.now, MeasuredAttitude(k.f));
    sp.baselink_rpy_valid = true;
    sp.manipulating = gm_.manipulating();
    for (int i = 0; i < 3; ++i) {
      sp.rpy_WB_rad[i] = ref.rpy[i];
      sp.rpy_rate_WB_radps[i] = ref.rate[i];
      sp.rpy_acc_WB_radps2[i] = ref.acc[i];
    }
    return sp;
  }
  if (!flying()) return std::nullopt;
  const supervision::Setpoint& target = sm_.target();
  sp.position_valid = true;
  for (int i = 0; i < 3; ++i) {
    sp.p_WC_m[i] = target.p[i];
    sp.v_WC_mps[i] = target.v[i];
    sp.a_WC_mps2[i] = target.a[i];
  }
  sp.yaw_valid = true;
  sp.yaw_rad = target.yaw;
  sp.yaw_rate_ff_radps = target.yaw_rate;
  sp.yaw_acc_ff_radps2 = target.yaw_acc;
  sp.hold_integrators = sm_.hold_integrators();
  return sp;
}

msg::ModeState Supervisor::ModeState(const Tick& k) const {
  const auto fs = sm_.state();
  msg::ModeState m{};
  m.header.sample_stamp_ns = k.f.now.ns;
  m.flight_state = fs;
  m.ground_mode = gm_.mode();
  m.motion_mode = motion_mode_;
  m.active_allocator = flying() ? delta_msg_ALLOC_FLIGHT
                                : (gm_.mode() != delta_msg_GM_FLYING ? delta_msg_ALLOC_GROUND : delta_msg_ALLOC_NONE);
  // A ground failsafe halts the motors; its reason stays visible until the next transition.
  const bool ground_reason = gm_.mode() != delta_msg_GM_FLYING || (ground_failsafe_ && fs == delta_msg_FS_ARM_OFF);
  const std::string& reason = gm_.mode() != delta_msg_GM_FLYING ? gm_.reason()
                              : ground_reason                   ? ground_failsafe_reason_
                                                                : sm_.reason();
  m.board_arm = k.in.board_arm;
  // ARM_OFF is only what the supervisor commands: until the board has acknowledged it, say so.
  const std::string shown =
      fs == delta_msg_FS_ARM_OFF && k.in.board_arm != delta_msg_BOARD_DISARMED
          ? reason + "; board not confirmed disarmed (" + std::string(msg::EnumName(k.in.board_arm)) + ")"
          : reason;
  std::snprintf(m.last_transition_reason, sizeof m.last_transition_reason, "%s", shown.c_str());
  m.last_request_id = last_request_id_;
  m.last_request_accepted = last_accepted_;
  std::snprintf(m.last_request_error, sizeof m.last_request_error, "%s", last_error_.c_str());
  std::snprintf(m.manipulation_status, sizeof m.manipulation_status, "%s", manipulation_status_.c_str());
  m.grasp_state = grasp_.state();
  std::snprintf(m.grasp_status, sizeof m.grasp_status, "%s", grasp_.status().c_str());
  m.grasp_mass_kg = grasp_.mass_kg();
  m.magnet_on = magnet_.on();
  m.magnet_mass_kg = magnet_.mass_kg();
  std::snprintf(m.magnet_status, sizeof m.magnet_status, "%s", magnet_.status().c_str());
  return m;
}

}  // namespace delta::supervision
