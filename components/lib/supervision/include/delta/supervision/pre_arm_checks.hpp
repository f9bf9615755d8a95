#pragma once
// The checks an ARM request must pass, as a PX4 user expects them: each one that fails refuses
// the request with its name and what it saw. Evaluated in this order; the first failure is the
// reason (the board first: a refused IMU topic also leaves the estimator without data, and the
// refusal is the cause worth naming).
//   board       link up with every topic announced and accepted (no negotiation refusal), and
//               its ARM_OFF acknowledged (after a bridge restart the arm state is unknown)
//   estimator   healthy robot state
//   battery     a voltage reading at or above the low-voltage threshold
//   servos      joint and gimbal states present, joints inside their limits
//   allocator   the flight allocator solves for the current shape (its command fresh and exact)
#include <string>
#include <vector>

#include "delta/msg/messages.hpp"

namespace delta::supervision {

struct PreArmInputs {
  bool estimator_healthy = false;
  std::string estimator_reason;
  bool board_status_fresh = false, board_link_up = false;
  std::string board_error;  // the bridge's last_error (a refused topic, ...)
  int board_refused_topics = 0;
  delta_msg_BoardArmState board_arm = delta_msg_BOARD_UNKNOWN;
  bool battery_fresh = false, battery_voltage_valid = false;
  double battery_V = 0.0, low_voltage_V = 0.0;
  int joints_expected = 0, gimbals_expected = 0;
  std::vector<double> joints_rad;  // as the robot state reports them
  int gimbal_count = 0;
  double joint_lower_rad = 0.0, joint_upper_rad = 0.0, joint_tolerance_rad = 0.0;
  bool allocator_fresh = false, allocator_solving = false;
  std::string allocator_reason;  // why not solving (stage and reason)
};

// Empty when every check passes, else "<check>: <what failed>".
std::string FirstFailedPreArmCheck(const PreArmInputs& in);

}  // namespace delta::supervision
