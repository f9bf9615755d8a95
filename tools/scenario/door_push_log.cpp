#include "scenario/door_push_log.hpp"

#include <cmath>

#include "delta/runtime/error.hpp"
#include "scenario/manipulation_mission.hpp"

namespace delta::tools {

DoorPushLog::DoorPushLog(const std::string& csv_path) : csv_(csv_path) {
  if (!csv_) throw runtime::ConfigError("cannot write '" + csv_path + "'");
  csv_ << "t_s,pushing,ee_x_m,ee_y_m,handle_x_m,handle_y_m,heading_rad,yaw_alpha_cmd_radps2,yaw_torque_cmd_Nm,"
          "force_est_N,handle_force_N,door_travel_m,door_speed_mps\n";
}

void DoorPushLog::Add(double t_s, ManipulationMission& mm, const Eigen::Vector3d& ee_W, const msg::PropSample& door,
                      bool pushing) {
  const msg::AllocatorDiagnostics& ground = mm.ground_diagnostics();
  const double heading_rad = StandingYaw(mm.session().robot_state());
  const double alpha_z = ground.target_alpha_C[2], estimate = mm.ExertedForceW().norm();
  if (pushing) {
    alpha_.Add(std::abs(alpha_z));
    if (std::isfinite(estimate)) {
      force_est_.Add(estimate);
      err_sq_ += (estimate - door.robot_force_N) * (estimate - door.robot_force_N);
      ++n_err_;
    }
  }
  csv_ << t_s << "," << pushing << "," << ee_W.x() << "," << ee_W.y() << "," << door.p_W_m[0] << "," << door.p_W_m[1]
       << "," << heading_rad << "," << alpha_z << "," << ground.target_wrench[5] << "," << estimate << ","
       << door.robot_force_N << "," << door.travel_m << "," << door.velocity_mps << "\n";
}

void DoorPushLog::SetMetrics(Metrics& m) const {
  const bool any = alpha_.total() > 0;
  m.Set("push_yaw_alpha_p50_radps2", any ? alpha_.Quantile(0.5) : NAN);
  m.Set("push_yaw_alpha_max_radps2", any ? alpha_.max() : NAN);
  m.Set("push_force_est_p50_N", n_err_ ? force_est_.Quantile(0.5) : NAN);
  m.Set("push_force_est_err_rms_N", n_err_ ? std::sqrt(err_sq_ / static_cast<double>(n_err_)) : NAN);
}

}  // namespace delta::tools
