#include "delta/supervision/command_blend.hpp"

#include <cmath>

namespace delta::supervision {

namespace {

bool IsAllocator(delta_msg_AllocatorId id) { return id == delta_msg_ALLOC_FLIGHT || id == delta_msg_ALLOC_GROUND; }

}  // namespace

void CommandBlend::Apply(core::Time now, msg::ActuatorCommand& c) {
  const double t_s = now.seconds();
  // Into an allocator from anything that was driving armed motors (the other allocator, or the
  // idle-armed safe value): ramp. Out of an allocator to the safe value: at once.
  if (have_last_ && c.allocator != last_.allocator && IsAllocator(c.allocator) && last_.armed) {
    from_ = last_;
    t_switch_ = t_s;
  }
  if (!IsAllocator(c.allocator)) {
    t_switch_ = -1.0;
    catching_up_ = false;
  }
  const bool slew = blending(t_s) || catching_up_;
  if (blending(t_s)) {
    const double s = (t_s - t_switch_) / duration_;
    for (int i = 0; i < c.rotor_count; ++i) {
      c.thrust_N[i] = (1.0 - s) * from_.thrust_N[i] + s * c.thrust_N[i];
      // The flight allocator continues the vectoring from the gimbals' angles itself, at their
      // rate limit, and cuts a rotor that would push down on the way: its angles stand (mixed with
      // the ground's they pointed a thrusting rotor at the floor). Into the ground allocator,
      // vectoring goes along the shorter way round.
      if (c.allocator != delta_msg_ALLOC_FLIGHT) {
        c.vectoring_rad[i] =
            from_.vectoring_rad[i] + s * std::remainder(c.vectoring_rad[i] - from_.vectoring_rad[i], 2.0 * M_PI);
      }
    }
  }
  if (slew && have_last_) {
    catching_up_ = false;
    for (int i = 0; i < c.rotor_count; ++i) {
      const double before = last_.armed ? last_.thrust_N[i] : 0.0;
      if (std::abs(c.thrust_N[i] - before) > max_step_) {
        c.thrust_N[i] = before + std::copysign(max_step_, c.thrust_N[i] - before);
        catching_up_ = true;
      }
    }
  }
  last_ = c;
  have_last_ = true;
}

}  // namespace delta::supervision
