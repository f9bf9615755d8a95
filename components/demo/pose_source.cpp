#include "demo/pose_source.hpp"

#include <cmath>

namespace delta::components::demo {

using namespace std::chrono_literals;

void PoseSource::Declare(runtime::Declarations& d) {
  out_ = &d.Output<msg::MocapPose>("pose", msg::topic::kDemoPose);
  radius_m_ =
      d.Parameter<double>("radius_m", 0.75, {.unit = "m", .min = 0.0, .max = 10.0, .description = "circle radius"});
  rate_radps_ =
      d.Parameter<double>("angular_rate_radps", 0.5,
                          {.unit = "rad/s", .min = -10.0, .max = 10.0, .description = "angular rate", .dynamic = true});
  height_m_ = d.Parameter<double>("height_m", 0.8, {.unit = "m", .min = 0.0, .max = 5.0, .description = "height"});
  d.Step("publish", [this](const runtime::TickContext& c) { return Tick(c); }, {.period = 10ms});
}

runtime::StepStatus PoseSource::Tick(const runtime::TickContext& ctx) {
  phase_rad_ += rate_radps_() * runtime::ToSeconds(ctx.dt);
  msg::MocapPose p{};
  p.header.sample_stamp_ns = ctx.now.ns;
  p.p_WB_m[0] = radius_m_() * std::cos(phase_rad_);
  p.p_WB_m[1] = radius_m_() * std::sin(phase_rad_);
  p.p_WB_m[2] = height_m_();
  p.q_WB[0] = std::cos(0.5 * phase_rad_);
  p.q_WB[3] = std::sin(0.5 * phase_rad_);
  p.tracking_valid = true;
  out_->Publish(p);
  return runtime::StepStatus::Ok();
}

}  // namespace delta::components::demo
