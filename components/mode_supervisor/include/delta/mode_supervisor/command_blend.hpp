#pragma once
// Hand-over between allocators without a jump in commanded thrust (issue 6): when the board
// command's source changes to an allocator (flight <-> ground, or from idling armed on the
// ground), thrusts and vectoring angles go linearly from the last command sent to the new
// allocator's over `duration_s`. A change to the supervisor's safe value (motors stopped or
// idling) is not blended: stopping is never delayed.
#include "delta/msg/messages.hpp"

namespace delta::supervisor {

class CommandBlend {
 public:
  explicit CommandBlend(double duration_s) : duration_(duration_s) {}
  // `c` is the source's command for this tick; on return, what goes to the board.
  void Apply(double t_s, msg::ActuatorCommand& c);
  bool blending(double t_s) const { return t_switch_ >= 0.0 && t_s - t_switch_ < duration_; }

 private:
  double duration_;
  bool have_last_ = false;
  msg::ActuatorCommand last_{}, from_{};
  double t_switch_ = -1.0;
};

}  // namespace delta::supervisor
