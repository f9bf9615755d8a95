#pragma once
// An allocation result as the allocator components publish it: the actuator command (thrusts,
// vectoring, stage) and the diagnostics fields every allocator fills the same way. Callers add
// what is specific (wrenches, the board's allocation inverse, the residual they check).
#include <cstdio>
#include <string>

#include "delta/allocation/result.hpp"
#include "delta/msg/messages.hpp"

namespace delta::components {

static_assert(static_cast<int>(allocation::Stage::kEased) == delta_msg_STAGE_EASED,
              "allocation::Stage and the IDL's SolverStage list the stages in the same order");

inline void ToMessages(const allocation::AllocationResult& r, delta_msg_AllocatorId id, int64_t sample_stamp_ns,
                       double solve_time_us, const std::string& reason_prefix, msg::ActuatorCommand& c,
                       msg::AllocatorDiagnostics& dg) {
  const int n = static_cast<int>(r.lambda.size());
  c = msg::ActuatorCommand{};
  c.header.sample_stamp_ns = sample_stamp_ns;
  c.allocator = id;
  c.stage = static_cast<delta_msg_SolverStage>(static_cast<int>(r.stage));
  c.solver_ok = r.ok;
  c.rotor_count = static_cast<uint8_t>(n);
  for (int i = 0; i < n; ++i) {
    c.thrust_N[i] = r.lambda[i];
    c.vectoring_rad[i] = r.phi[i];
  }
  dg = msg::AllocatorDiagnostics{};
  dg.header.sample_stamp_ns = sample_stamp_ns;
  dg.allocator = id;
  dg.stage = c.stage;
  std::snprintf(dg.stage_reason, sizeof dg.stage_reason, "%s%s", reason_prefix.c_str(), r.reason.c_str());
  dg.iterations = static_cast<uint32_t>(r.iterations);
  dg.solve_time_us = solve_time_us;
  dg.residual_norm = r.residual;
  dg.saturated_mask = r.saturated_mask;
  dg.infeasible = r.infeasible;
}

}  // namespace delta::components
