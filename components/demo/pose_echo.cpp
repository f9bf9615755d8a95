#include "demo/pose_echo.hpp"

namespace delta::components::demo {

using namespace std::chrono_literals;

void PoseEcho::Declare(runtime::Declarations& d) {
  in_ = &d.Input<msg::MocapPose>("pose", msg::topic::kDemoPose, {.required = true, .max_age = 100ms});
  out_ = &d.Output<msg::MocapPose>("echo", msg::topic::kDemoEcho);
  msg::MocapPose safe{};
  safe.tracking_valid = false;
  out_->SetSafeValue(safe);
  d.Step("echo", [this](const runtime::TickContext& c) { return Tick(c); }, {.trigger_input = "pose"});
}

runtime::StepStatus PoseEcho::Tick(const runtime::TickContext&) {
  if (!in_->updated()) return runtime::StepStatus::Ok();
  const auto& p = in_->value();
  if (!p.tracking_valid) return runtime::StepStatus::Error("received a pose with tracking_valid = false");
  out_->Publish(p);
  return runtime::StepStatus::Ok();
}

}  // namespace delta::components::demo
