#pragma once
// Hand-over between allocators without a jump in commanded thrust: when the board
// command's source changes to an allocator (flight <-> ground, or from idling armed on the
// ground), thrusts go linearly from the last command sent to the new allocator's over
// `duration_s`, and so do the vectoring angles into the ground allocator (the flight allocator's
// own continue from the gimbals' measured angles at their rate limit). Within the blend, and
// after it until the board command has caught up with the source, no rotor's thrust changes by
// more than `max_step_N` between two commands (a solver that brings a rotor in late, e.g. once
// its gimbal has turned up, would otherwise step it). A change to the supervisor's safe value (motors stopped or
// idling) is not blended: stopping is never delayed.
#include "delta/core/time.hpp"
#include "delta/msg/messages.hpp"

namespace delta::supervision {

class CommandBlend {
 public:
  explicit CommandBlend(double duration_s, double max_step_N = 1.5) : duration_(duration_s), max_step_(max_step_N) {}
  // `c` is the source's command for this tick; on return, what goes to the board.
  void Apply(core::Time now, msg::ActuatorCommand& c);
  bool blending(double t_s) const { return t_switch_ >= 0.0 && t_s - t_switch_ < duration_; }

 private:
  double duration_, max_step_;
  bool catching_up_ = false;
  bool have_last_ = false;
  msg::ActuatorCommand last_{}, from_{};
  double t_switch_ = -1.0;
};

}  // namespace delta::supervision
