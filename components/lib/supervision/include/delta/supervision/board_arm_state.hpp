#pragma once
// The board's arm state as the supervisor must take it: what the bridge says the board last
// acknowledged, or UNKNOWN when the status is stale or the bridge has had no acknowledgement since
// it (re)started. Only BOARD_DISARMED means the propellers are certainly stopped.
#include "delta/msg/messages.hpp"

namespace delta::supervision {

inline delta_msg_BoardArmState BoardArmFrom(bool status_fresh, const msg::BoardStatus& s) {
  if (!status_fresh || !s.arm_state_known) return delta_msg_BOARD_UNKNOWN;
  if (!s.armed) return delta_msg_BOARD_DISARMED;
  return s.force_landing ? delta_msg_BOARD_FORCE_LANDING : delta_msg_BOARD_ARMED;
}

}  // namespace delta::supervision
