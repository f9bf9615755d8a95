#pragma once
#include <memory>
#include <vector>

#include "delta/runtime/component.hpp"

namespace delta::components::demo {

// Latency benchmark pair. BenchPong answers each ping at once; BenchPing sends a ping when the
// previous answer arrived (or after a timeout) and records round-trip times from stamps.
// Both sides run through executors exactly as control components do.
class BenchPong final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;

 private:
  runtime::InputPort<msg::MocapPose>* in_ = nullptr;
  runtime::OutputPort<msg::MocapPose>* out_ = nullptr;
};

class BenchPing final : public runtime::Component {
 public:
  void Declare(runtime::Declarations& d) override;
  void Configure() override;
  // Round trips in ns, in order of arrival.
  const std::vector<int64_t>& rtts() const { return rtts_; }

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx);
  runtime::InputPort<msg::MocapPose>* in_ = nullptr;
  runtime::OutputPort<msg::MocapPose>* out_ = nullptr;
  runtime::Param<int64_t> samples_;
  runtime::Param<std::string> output_file_;
  std::vector<int64_t> rtts_;
  int64_t sent_ns_ = 0;
  uint32_t seq_ = 0;
  bool written_ = false;
};

}  // namespace delta::components::demo
