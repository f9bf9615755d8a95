#pragma once
// The ports every allocator component declares: the robot state (required, 100 ms), the
// setpoint (optional, 1 s), its command (safe value: zero thrust, solver_ok false, tagged with
// the allocator) and its diagnostics.
#include <chrono>
#include <string_view>

#include "delta/runtime/component.hpp"

namespace delta::components {

struct AllocatorPorts {
  runtime::InputPort<msg::RobotState>* state = nullptr;
  runtime::InputPort<msg::PoseSetpoint>* setpoint = nullptr;
  runtime::OutputPort<msg::ActuatorCommand>* command = nullptr;
  runtime::OutputPort<msg::AllocatorDiagnostics>* diagnostics = nullptr;
};

inline AllocatorPorts DeclareAllocatorPorts(runtime::Declarations& d, delta_msg_AllocatorId id,
                                            std::string_view command_topic, std::string_view diagnostics_topic) {
  using namespace std::chrono_literals;
  AllocatorPorts p;
  p.state = &d.Input<msg::RobotState>("state", msg::topic::kRobotState, {.required = true, .max_age = 100ms});
  p.setpoint = &d.Input<msg::PoseSetpoint>("setpoint", msg::topic::kSetpoint, {.required = false, .max_age = 1s});
  p.command = &d.Output<msg::ActuatorCommand>("command", command_topic);
  p.diagnostics = &d.Output<msg::AllocatorDiagnostics>("diagnostics", diagnostics_topic);
  msg::ActuatorCommand safe{};
  safe.allocator = id;
  safe.solver_ok = false;
  p.command->SetSafeValue(safe);
  return p;
}

}  // namespace delta::components
