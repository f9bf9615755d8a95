#include "scenario/lockstep_backend.hpp"

#include <chrono>
#include <stdexcept>

#include "delta/runtime/component.hpp"
#include "delta/runtime/registry.hpp"

namespace delta::tools {

using namespace std::chrono_literals;

class MissionComponent final : public runtime::Component {
 public:
  explicit MissionComponent(LockstepBackend* b) : backend_(b) {}
  void Declare(runtime::Declarations& d) override {
    mode_ = &d.Input<msg::ModeState>("mode", msg::topic::kModeState, {.required = false});
    status_ = &d.Input<msg::BoardStatus>("status", msg::topic::kBoardStatus, {.required = false});
    ik_ = &d.Input<msg::IkStatus>("ik", msg::topic::kIkStatus, {.required = false});
    state_ = &d.Input<msg::RobotState>("state", msg::topic::kRobotState, {.required = false, .queue = 64});
    board_ = &d.Input<msg::ActuatorCommand>("board", msg::topic::kBoardCommand, {.required = false, .queue = 64});
    flight_ = &d.Input<msg::ActuatorCommand>("flight", msg::topic::kFlightCommand, {.required = false, .queue = 64});
    diag_ = &d.Input<msg::AllocatorDiagnostics>("diagnostics", msg::topic::kFlightDiagnostics,
                                                {.required = false, .queue = 64});
    ground_diag_ = &d.Input<msg::AllocatorDiagnostics>("ground_diagnostics", msg::topic::kGroundDiagnostics,
                                                       {.required = false, .queue = 64});
    mocap_ = &d.Input<msg::MocapPose>("mocap", msg::topic::kMocapPose, {.required = false, .queue = 64});
    props_ = &d.Input<msg::PropState>("props", msg::topic::kSimProps, {.required = false, .queue = 64});
    request_ = &d.Output<msg::ModeCommand>("request", msg::topic::kModeCommand);
    trajectory_ = &d.Output<msg::PoseSetpoint>("trajectory", msg::topic::kTrajectory);
    ee_ = &d.Output<msg::EndEffectorTarget>("ee_target", msg::topic::kEndEffectorTarget);
    teleop_ = &d.Output<msg::TeleopCommand>("teleop", msg::topic::kTeleop);
    d.Step("mission", [this](const runtime::TickContext& c) { return Tick(c); }, {.period = 10ms});
  }
  uint32_t matched() const { return request_->matched(); }

 private:
  runtime::StepStatus Tick(const runtime::TickContext& ctx) {
    Inbox in;
    if (mode_->has_value()) in.mode = mode_->value();
    if (status_->has_value()) in.status = status_->value();
    if (ik_->has_value()) in.ik = ik_->value();
    if (state_->has_value()) in.state = state_->value();
    for (const auto& s : state_->received()) in.states.push_back(s);
    for (const auto& c : board_->received()) in.board.push_back(c);
    for (const auto& c : flight_->received()) in.flight.push_back(c);
    for (const auto& g : diag_->received()) in.diagnostics.push_back(g);
    for (const auto& g : ground_diag_->received()) in.diagnostics.push_back(g);
    in.mocap_samples = mocap_->received().size();
    for (const auto& p : props_->received()) in.prop_samples.push_back(p);
    if (!in.prop_samples.empty()) in.props = in.prop_samples.back();
    LockstepBackend::Outbox out;
    backend_->OnTick(ctx.now.seconds(), in, &out);
    for (const auto& c : out.cmds) request_->Publish(c);
    for (const auto& t : out.traj) trajectory_->Publish(t);
    for (const auto& t : out.ee) ee_->Publish(t);
    for (const auto& t : out.teleop) teleop_->Publish(t);
    return runtime::StepStatus::Ok();
  }

  LockstepBackend* backend_;
  runtime::InputPort<msg::ModeState>* mode_ = nullptr;
  runtime::InputPort<msg::BoardStatus>* status_ = nullptr;
  runtime::InputPort<msg::IkStatus>* ik_ = nullptr;
  runtime::InputPort<msg::RobotState>* state_ = nullptr;
  runtime::InputPort<msg::ActuatorCommand>* board_ = nullptr;
  runtime::InputPort<msg::ActuatorCommand>* flight_ = nullptr;
  runtime::InputPort<msg::AllocatorDiagnostics>* diag_ = nullptr;
  runtime::InputPort<msg::AllocatorDiagnostics>* ground_diag_ = nullptr;
  runtime::InputPort<msg::MocapPose>* mocap_ = nullptr;
  runtime::InputPort<msg::PropState>* props_ = nullptr;
  runtime::OutputPort<msg::ModeCommand>* request_ = nullptr;
  runtime::OutputPort<msg::PoseSetpoint>* trajectory_ = nullptr;
  runtime::OutputPort<msg::EndEffectorTarget>* ee_ = nullptr;
  runtime::OutputPort<msg::TeleopCommand>* teleop_ = nullptr;
};

LockstepBackend::LockstepBackend(const runtime::DdsConfig& dds) {
  runtime::ComponentRegistry registry;
  registry.Register(
      "scenario_mission",
      [this] {
        auto m = std::make_unique<MissionComponent>(this);
        mission_ = m.get();
        return m;
      },
      "the scenario script as a lockstep party");
  runtime::HostOptions o;
  o.process = "scenario";
  o.components = {{"scenario_mission", "mission"}};
  o.sim_time = true;
  host_ = std::make_unique<runtime::Host>(o, registry, dds);
  host_->Start();
}

LockstepBackend::~LockstepBackend() {
  Release();
  host_->RequestStop();
  host_->Join();
}

void LockstepBackend::Release() {
  std::lock_guard l(mu_);
  released_ = true;
  cv_.notify_all();
}

void LockstepBackend::OnTick(double now_s, const Inbox& arrived, Outbox* out) {
  std::unique_lock l(mu_);
  if (!first_tick_) first_tick_ = std::chrono::steady_clock::now();
  now_s_ = now_s;
  pending_.Append(arrived);
  if (released_) return;
  script_turn_ = true;
  cv_.notify_all();
  cv_.wait(l, [&] { return !script_turn_ || released_; });
  std::swap(*out, out_);
  out_ = Outbox{};
}

double LockstepBackend::WallSinceFirstTick() {
  std::lock_guard l(mu_);
  return first_tick_ ? std::chrono::duration<double>(std::chrono::steady_clock::now() - *first_tick_).count() : 0.0;
}

double LockstepBackend::Now() {
  std::lock_guard l(mu_);
  return now_s_;
}

void LockstepBackend::Wait() {
  std::unique_lock l(mu_);
  script_turn_ = false;
  cv_.notify_all();
  if (!cv_.wait_for(l, 10s, [&] { return script_turn_ || released_; })) {
    throw std::runtime_error(
        "lockstep stalled: no tick of simulated time for 10 s (is the simulator running with this party counted?)");
  }
}

void LockstepBackend::Collect(Inbox& in) {
  std::lock_guard l(mu_);
  in.Append(pending_);
  pending_.ClearStreams();
}

void LockstepBackend::Send(const msg::ModeCommand& c) {
  std::lock_guard l(mu_);
  out_.cmds.push_back(c);
}

void LockstepBackend::Send(const msg::PoseSetpoint& s) {
  std::lock_guard l(mu_);
  out_.traj.push_back(s);
}

void LockstepBackend::Send(const msg::EndEffectorTarget& t) {
  std::lock_guard l(mu_);
  out_.ee.push_back(t);
}

void LockstepBackend::Send(const msg::TeleopCommand& t) {
  std::lock_guard l(mu_);
  out_.teleop.push_back(t);
}

bool LockstepBackend::SupervisorMatched() { return mission_ && mission_->matched() > 0; }

}  // namespace delta::tools
