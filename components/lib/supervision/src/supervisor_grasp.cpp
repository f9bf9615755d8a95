// CMD_GRASP / CMD_RELEASE: the end links close on an object through the joint servos
// (grasp_monitor.hpp). The supervisor accepts a grasp only where the joints may move freely
// (hovering, or on the ground before standing) and a release only where the object cannot fall
// from the air; while the grasp is engaged it alone sets the joints.
#include <cmath>
#include <cstdio>

#include "delta/allocation/grasp_payload.hpp"
#include "delta/model/grasp_geometry.hpp"
#include "delta/supervision/supervisor.hpp"

namespace delta::supervision {

namespace {

std::string State(delta_msg_FlightState fs, delta_msg_GroundMode gm) {
  return std::string(msg::EnumName(fs)) + ", " + std::string(msg::EnumName(gm));
}

}  // namespace

// The joints the grasp closes to, from the request's form: a width (the object's; the links
// close `squeeze` narrower, their torque limit stops them on it) or the angles themselves.
std::optional<Supervisor::GraspShapes> Supervisor::GraspJoints(const msg::ModeCommand& r, double* mass_kg,
                                                               std::string* error) const {
  const int n = desc_.joint_count();
  const bool by_width = r.arg_count >= 1 && r.args[0] == delta_msg_GRASP_BY_WIDTH;
  const bool by_joints = r.arg_count >= 1 && r.args[0] == delta_msg_GRASP_BY_JOINTS;
  const int values = by_width ? 1 : n;
  if ((!by_width && !by_joints) || (r.arg_count != 1 + values && r.arg_count != 2 + values)) {
    *error = "grasp: WIDTH [MASS] or joints Q1.." + std::to_string(n) + " [MASS] expected";
    return std::nullopt;
  }
  *mass_kg = r.arg_count == 2 + values ? r.args[1 + values] : 0.0;
  if (!std::isfinite(*mass_kg) || *mass_kg < 0.0) {
    *error = "grasp: the object's mass must be a finite number >= 0 kg (got " + std::to_string(*mass_kg) + ")";
    return std::nullopt;
  }
  if (by_width) {
    std::string why;
    const auto q = model::EqualJointsForGap(desc_, r.args[1] - config_.grasp_squeeze_m, &why);
    if (!q) {
      *error = "grasp: an object " + std::to_string(r.args[1]).substr(0, 5) + " m wide cannot be held: " + why;
      return std::nullopt;
    }
    // An object wider than the links open holds where they close to.
    return GraspShapes{*q, model::EqualJointsForGap(desc_, r.args[1], &why).value_or(*q)};
  }
  std::vector<double> q;
  *error = CheckJointTargets(r.args + 1, n, "grasp", q);
  if (!error->empty()) return std::nullopt;
  const Eigen::VectorXd close = Eigen::Map<const Eigen::VectorXd>(q.data(), n);
  return GraspShapes{close, close};
}

bool Supervisor::Grasp(const Tick& k, const msg::ModeCommand& r, std::string* error) {
  const auto fs = sm_.state();
  if (!JointsMayMove() || gm_.mode() != delta_msg_GM_FLYING || motion_mode_ != delta_msg_MM_LOCOMOTION) {
    *error = "grasp: only while hovering, or on the ground before standing, in LOCOMOTION (now " +
             State(fs, gm_.mode()) + ", " + std::string(msg::EnumName(motion_mode_)) + ")";
    return false;
  }
  if (grasp_.engaged()) {
    *error = "grasp: already " + grasp_.status() + "; release first";
    return false;
  }
  const auto& s = k.f.state.value;
  Eigen::VectorXd open(desc_.joint_count());
  if (!joint_targets_.empty()) {
    open = Eigen::Map<const Eigen::VectorXd>(joint_targets_.data(), desc_.joint_count());
  } else if (s && s->joint_count == desc_.joint_count()) {
    open = Eigen::Map<const Eigen::VectorXd>(s->joint_angle_rad, desc_.joint_count());
  } else {
    *error = "grasp: the joints' angles are not known yet (no robot state)";
    return false;
  }
  double mass_kg = 0.0;
  const auto shapes = GraspJoints(r, &mass_kg, error);
  if (!shapes) return false;
  model::Kinematics kin(desc_);
  model::ComputeKinematics(desc_, kin, shapes->hold, Eigen::VectorXd::Zero(desc_.link_count()));
  if (mass_kg > 0.0) {
    // Beyond the payload this shape can fly (delta analyze payload's analysis) it is refused, not flown.
    if (!payload_alloc_) payload_alloc_ = std::make_unique<allocation::FlightAllocator>(desc_.link_count());
    const double limit = allocation::MaxGraspPayloadKg(desc_, kin, *payload_alloc_, config_.grasp_friction_mu);
    if (mass_kg > limit) {
      char b[192];
      std::snprintf(b, sizeof b,
                    "grasp: %.3f kg is beyond the payload limit of %.3f kg for this shape (delta analyze payload)",
                    mass_kg, limit);
      *error = b;
      return false;
    }
  }
  const supervision::GripCheck grip{model::SqueezeTorquePerNewton(desc_, kin), desc_.joint.stall_torque_Nm,
                                    config_.grasp_friction_mu, desc_.gravity_mps2, config_.grasp_grip_margin};
  grasp_.Close(open, shapes->close, mass_kg, k.f.now.seconds(), grip);
  joint_targets_.assign(shapes->close.data(), shapes->close.data() + shapes->close.size());
  return true;
}

bool Supervisor::ReleaseGrasp(const Tick& k, std::string* error) {
  if (grasp_.state() == delta_msg_GRASP_OPEN) {
    *error = "release: nothing is grasped";
    return false;
  }
  if (grasp_.state() == delta_msg_GRASP_HELD && flying()) {
    *error = "release: holding an object in flight (" + State(sm_.state(), gm_.mode()) + "): it would fall; land first";
    return false;
  }
  const auto& q = grasp_.Release("released (" + State(sm_.state(), gm_.mode()) + ")");
  joint_targets_.assign(q.data(), q.data() + q.size());
  k.Log(LogLine::Level::kInfo, "grasp released");
  return true;
}

void Supervisor::SuperviseGrasp(const Tick& k) {
  if (!grasp_.engaged()) return;
  grasp_.Update(k.f.now.seconds(), k.f.servos.value.value_or(msg::ServoStates{}), k.f.servos.fresh);
  if (grasp_.engaged()) return;
  // Failed or lost: the joints go back open, and it is said once.
  const auto& q = grasp_.joint_targets();
  joint_targets_.assign(q.data(), q.data() + q.size());
  k.Log(LogLine::Level::kWarn, grasp_.status());
}

}  // namespace delta::supervision
