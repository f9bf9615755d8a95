#pragma once
// How many lockstep parties a simulated-time bringup has: every executor of a component process
// that runs on its own (not hosted by the simulator) acknowledges each step, and the simulator
// waits for that many. Computed from the components' declarations, so that a bringup never
// carries a hand-kept count (its simulator command says ${lockstep_parties}).
#include "delta/runtime/bringup.hpp"
#include "delta/runtime/registry.hpp"

namespace delta::runtime {

// The executors the hosts of `bringup`'s own component processes will build: one per executor
// entry, one per step no entry lists (components are declared, nothing is started).
int LockstepParties(const Bringup& bringup, const ComponentRegistry& registry);

}  // namespace delta::runtime
