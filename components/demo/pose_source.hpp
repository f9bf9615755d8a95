#pragma once
#include "delta/runtime/component.hpp"

namespace delta::components::demo {

// Publishes a pose moving on a horizontal circle: a stand-in data source for the demo and
// for runtime tests, before the simulator exists.
//
// outputs: pose (delta/demo/pose, MocapPose)
// params:  radius_m, angular_rate_radps (dynamic), height_m
class PoseSource final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  runtime::OutputPort<msg::MocapPose>* out_ = nullptr;
  runtime::Param<double> radius_m_, rate_radps_, height_m_;
  double phase_rad_ = 0.0;
};

}  // namespace delta::components::demo
