#include "delta/supervision/grasp_monitor.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace delta::supervision {

namespace {

struct JointReading {
  Eigen::VectorXd angle, load;  // per joint; NaN where the servo did not report
};

JointReading Joints(const msg::ServoStates& s, int n) {
  JointReading r{Eigen::VectorXd::Constant(n, NAN), Eigen::VectorXd::Constant(n, NAN)};
  for (int i = 0; i < s.count && i < static_cast<int>(std::size(s.servos)); ++i) {
    const auto& sv = s.servos[i];
    if (sv.kind != delta_msg_SERVO_JOINT || sv.link >= n) continue;
    r.angle[sv.link] = sv.angle_rad;
    r.load[sv.link] = sv.load_frac;
  }
  return r;
}

std::string Fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[192];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

void GraspMonitor::Close(const Eigen::VectorXd& open, const Eigen::VectorXd& close, double mass_kg, double now_s,
                         GripCheck grip) {
  check_ = std::move(grip);
  open_ = open;
  close_ = targets_ = close;
  mass_kg_ = mass_kg;
  started_s_ = now_s;
  loaded_since_s_ = unloaded_since_s_ = -1.0;
  baseline_.resize(0);  // taken from the first servo states of the closing
  state_ = delta_msg_GRASP_CLOSING;
  status_ = "closing the end links";
}

const Eigen::VectorXd& GraspMonitor::Release(const std::string& why) {
  state_ = delta_msg_GRASP_OPEN;
  status_ = why;
  targets_ = open_;
  return targets_;
}

std::string GraspMonitor::WeakGrip(const Eigen::VectorXd& squeeze_frac) const {
  if (check_.torque_per_N.size() != squeeze_frac.size() || mass_kg_ <= 0.0) return "";
  // The squeeze the servos' loads say (the least over the joints), and what it carries.
  const double squeeze_N =
      (squeeze_frac.cwiseAbs() * check_.stall_torque_Nm).cwiseQuotient(check_.torque_per_N).minCoeff();
  const double carries_kg = 2.0 * check_.friction_mu * squeeze_N / (check_.gravity_mps2 * check_.margin);
  if (mass_kg_ <= carries_kg) return "";
  char b[192];
  std::snprintf(b, sizeof b,
                "grasp failed: the squeeze (%.1f N a side at mu %.2f) carries %.2f kg with a margin of %.1f, the "
                "object is %.2f kg",
                squeeze_N, check_.friction_mu, carries_kg, check_.margin, mass_kg_);
  return b;
}

void GraspMonitor::Fail(const std::string& why) {
  state_ = delta_msg_GRASP_FAILED;
  status_ = why;
  targets_ = open_;
}

void GraspMonitor::Update(double now_s, const msg::ServoStates& servos, bool fresh) {
  if (!engaged()) return;
  if (!fresh) return Fail("grasp failed: no joint servo states (the grasp cannot be watched)");
  const JointReading j = Joints(servos, static_cast<int>(close_.size()));
  if (!j.load.allFinite()) return Fail("grasp failed: a joint servo does not report its load");
  // The squeeze: the load each joint gained towards its closing angle since the closing began.
  // The joints carry load of their own (lying in the standard shape the twin's read 0.44 of stall
  // with nothing between the links), so an absolute load would count that as a grasp.
  if (baseline_.size() != j.load.size()) baseline_ = j.load;
  const Eigen::VectorXd towards = (close_ - open_).cwiseSign();
  const double least = (j.load - baseline_).cwiseProduct(towards).minCoeff();
  const bool loaded = least >= p_.hold_load_frac;
  if (state_ == delta_msg_GRASP_CLOSING) {
    loaded_since_s_ = loaded ? (loaded_since_s_ < 0 ? now_s : loaded_since_s_) : -1.0;
    if (loaded_since_s_ >= 0 && now_s - loaded_since_s_ >= p_.hold_s) {
      if (const std::string weak = WeakGrip(j.load - baseline_); !weak.empty()) return Fail(weak);
      state_ = delta_msg_GRASP_HELD;
      grip_ = j.angle;
      status_ = Fmt("holding: the joints squeeze with %.0f %% of stall more than before closing", 100.0 * least);
    } else if (!loaded && (j.angle - close_).cwiseAbs().maxCoeff() <= p_.reached_rad) {
      Fail(
          Fmt("grasp failed: the end links closed to their angles without meeting anything (squeeze %.0f %% < %.0f %%)",
              100.0 * least, 100.0 * p_.hold_load_frac));
    } else if (now_s - started_s_ > p_.timeout_s) {
      Fail(Fmt("grasp failed: not holding after %.1f s (squeeze %.0f %% of stall)", p_.timeout_s, 100.0 * least));
    }
    return;
  }
  const double closed_past = (j.angle - grip_).cwiseProduct(towards).maxCoeff();
  if (closed_past > p_.reached_rad)
    return Fail(Fmt("grasp lost: a joint closed %.3f rad past where it held the object (it slipped out)", closed_past));
  unloaded_since_s_ = loaded ? -1.0 : (unloaded_since_s_ < 0 ? now_s : unloaded_since_s_);
  if (unloaded_since_s_ >= 0 && now_s - unloaded_since_s_ >= p_.lost_s)
    Fail(Fmt("grasp lost: the joints' squeeze fell to %.0f %% of stall (below %.0f %% for %.1f s)", 100.0 * least,
             100.0 * p_.hold_load_frac, p_.lost_s));
}

}  // namespace delta::supervision
