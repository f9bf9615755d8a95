#pragma once
#include "delta/runtime/component.hpp"

namespace delta::components::demo {

// Republishes every pose it receives (keeping sample_stamp), so that a chain of processes can
// be observed end to end. A pose with tracking_valid = false is an error of the step (safe
// output: a pose flagged invalid).
//
// inputs:  pose (delta/demo/pose, required, max_age param)
// outputs: echo (delta/demo/echo)
class PoseEcho final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  runtime::InputPort<msg::MocapPose>* in_ = nullptr;
  runtime::OutputPort<msg::MocapPose>* out_ = nullptr;
};

}  // namespace delta::components::demo
