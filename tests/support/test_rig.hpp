#pragma once
// In-process rig for executor tests: components declared and attached to a participant on the
// test domain, executors built with an injected ManualClock and stepped with RunOnce(t).
// In-process DDS delivery is synchronous, so these tests are deterministic without sleeps.
#include <memory>
#include <vector>

#include "delta/runtime/executor.hpp"
#include "delta/runtime/participant.hpp"
#include "test_domain.hpp"

namespace delta::testing {

struct RigComponent {
  runtime::ComponentRecord record;
  runtime::ComponentHealth health;
};

class TestRig {
 public:
  explicit TestRig(bool sim_time = false)
      : participant_(TestDds(), runtime::ParticipantIdentity{"rig", ""}), sim_time_(sim_time) {}

  RigComponent& Add(const std::string& name, std::unique_ptr<runtime::Component> c) {
    auto rc = std::make_unique<RigComponent>();
    rc->record.name = name;
    rc->record.type = name;
    rc->record.params = runtime::ParameterSet(name);
    rc->record.component = std::move(c);
    runtime::Declarations d(rc->record);
    rc->record.component->Declare(d);
    rc->record.params.Bind({}, {});
    rc->record.component->Configure();
    for (auto& in : rc->record.inputs) in->Attach(participant_, sim_time_);
    for (auto& out : rc->record.outputs) out->Attach(participant_);
    comps_.push_back(std::move(rc));
    return *comps_.back();
  }

  std::unique_ptr<runtime::Executor> MakeExecutor(std::vector<RigComponent*> members, runtime::OutputMode mode,
                                                  runtime::Duration period) {
    runtime::ExecutorSpec spec;
    spec.name = "rig/exec";
    spec.period = period;
    spec.mode = mode;
    for (auto* m : members) {
      for (auto& s : m->record.steps) spec.members.push_back({&m->record, &s, &m->health});
    }
    return std::make_unique<runtime::Executor>(std::move(spec), clock_, sim_time_);
  }

  runtime::Participant& participant() { return participant_; }
  runtime::ManualClock& clock() { return clock_; }

 private:
  runtime::Participant participant_;
  runtime::ManualClock clock_;
  bool sim_time_;
  std::vector<std::unique_ptr<RigComponent>> comps_;
};

}  // namespace delta::testing
