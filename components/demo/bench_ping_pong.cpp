#include "demo/bench_ping_pong.hpp"

#include <fstream>

namespace delta::components::demo {

using namespace std::chrono_literals;

void BenchPong::Declare(runtime::Declarations& d) {
  in_ = &d.Input<msg::MocapPose>("ping", msg::topic::kBenchPing, {.required = false, .queue = 4});
  out_ = &d.Output<msg::MocapPose>("pong", msg::topic::kBenchPong);
  d.Step("answer",
         [this](const runtime::TickContext&) {
           for (const auto& p : in_->received()) out_->Publish(p);
           return runtime::StepStatus::Ok();
         },
         {.trigger_input = "ping"});
}

void BenchPing::Declare(runtime::Declarations& d) {
  in_ = &d.Input<msg::MocapPose>("pong", msg::topic::kBenchPong, {.required = false, .queue = 4});
  out_ = &d.Output<msg::MocapPose>("ping", msg::topic::kBenchPing);
  samples_ = d.Parameter<int64_t>("samples", 10000, {.min = 1.0, .max = 1e7, .description = "round trips to measure"});
  output_file_ =
      d.Parameter<std::string>("output_file", "", {.description = "where to write the round trips (ns, one per line)"});
  // The trigger is the answer; the period is the timeout that restarts the exchange after a loss.
  d.Step("ping", [this](const runtime::TickContext& c) { return Tick(c); }, {.period = 20ms, .trigger_input = "pong"});
}

void BenchPing::Configure() { rtts_.reserve(static_cast<size_t>(samples_())); }

runtime::StepStatus BenchPing::Tick(const runtime::TickContext& ctx) {
  // Tick time of a triggered executor = wake-up time on the monotonic clock.
  const int64_t now = ctx.now.ns;
  bool answered = false;
  for (const auto& p : in_->received()) {
    if (p.header.seq != 0 && static_cast<uint32_t>(p.p_WB_m[0]) == seq_) {
      rtts_.push_back(now - sent_ns_);
      answered = true;
    }
  }
  if (static_cast<int64_t>(rtts_.size()) >= samples_()) {
    if (!written_ && !output_file_().empty()) {
      std::ofstream f(output_file_());
      for (auto r : rtts_) f << r << "\n";
      written_ = true;
    }
    return runtime::StepStatus::Ok();
  }
  if (answered || sent_ns_ == 0 || now - sent_ns_ > 20'000'000) {
    msg::MocapPose p{};
    p.header.sample_stamp_ns = ctx.now.ns;
    p.p_WB_m[0] = static_cast<double>(++seq_);
    sent_ns_ = now;
    out_->Publish(p);
  }
  return runtime::StepStatus::Ok();
}

}  // namespace delta::components::demo
