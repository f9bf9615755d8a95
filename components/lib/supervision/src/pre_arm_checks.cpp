#include "delta/supervision/pre_arm_checks.hpp"

#include <cstdio>

namespace delta::supervision {

std::string FirstFailedPreArmCheck(const PreArmInputs& in) {
  char b[200];
  if (!in.board_status_fresh) return "board: no status from the Spinal bridge";
  if (!in.board_link_up)
    return "board: link down" + (in.board_error.empty() ? std::string() : " (" + in.board_error + ")");
  if (in.board_refused_topics > 0) {
    return "board: " + std::to_string(in.board_refused_topics) + " topic(s) refused in negotiation; " + in.board_error;
  }
  if (!in.board_error.empty()) return "board: " + in.board_error;
  switch (in.board_arm) {
    case delta_msg_BOARD_UNKNOWN:
      return "board: arm state unknown (no ARM_OFF acknowledged since the bridge started; it is re-sent at 2 Hz)";
    case delta_msg_BOARD_ARMED:
      return "board: still armed (ARM_OFF not acknowledged)";
    case delta_msg_BOARD_FORCE_LANDING:
      return "board: force landing (ARM_OFF not acknowledged)";
    case delta_msg_BOARD_DISARMED:
      break;
  }
  if (!in.estimator_healthy) return "estimator: unhealthy (" + in.estimator_reason + ")";
  if (!in.battery_fresh || !in.battery_voltage_valid) return "battery: no voltage reading from the board";
  if (in.battery_V < in.low_voltage_V) {
    std::snprintf(b, sizeof b, "battery: %.2f V below the low-voltage threshold %.2f V", in.battery_V,
                  in.low_voltage_V);
    return b;
  }
  if (static_cast<int>(in.joints_rad.size()) != in.joints_expected || in.gimbal_count != in.gimbals_expected) {
    std::snprintf(b, sizeof b, "servos: %zu joint and %d gimbal states, the description has %d and %d",
                  in.joints_rad.size(), in.gimbal_count, in.joints_expected, in.gimbals_expected);
    return b;
  }
  for (size_t j = 0; j < in.joints_rad.size(); ++j) {
    const double q = in.joints_rad[j];
    if (!(q >= in.joint_lower_rad - in.joint_tolerance_rad && q <= in.joint_upper_rad + in.joint_tolerance_rad)) {
      std::snprintf(b, sizeof b, "servos: q%zu = %.7g rad outside the joint limits [%.7g, %.7g]", j + 1, q,
                    in.joint_lower_rad, in.joint_upper_rad);
      return b;
    }
  }
  if (!in.allocator_fresh) return "allocator: no fresh flight allocator command";
  if (!in.allocator_solving)
    return "allocator: the flight allocator does not solve for this shape (" + in.allocator_reason + ")";
  return "";
}

}  // namespace delta::supervision
