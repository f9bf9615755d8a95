#pragma once
// Lockstep backend: the scenario script is a party of the simulator's lockstep. A component
// ("scenario_mission") hosted in this process in simulated time hands each of its 10 ms ticks
// to the script thread and waits until the script waits again; what the script sends is
// published by that tick, what the stack published reaches the script through the tick's inputs.
// The script therefore sees and acts at the same simulated times in every run.
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

#include "delta/runtime/host.hpp"
#include "scenario/session_backend.hpp"

namespace delta::tools {

class MissionComponent;

class LockstepBackend final : public SessionBackend {
 public:
  explicit LockstepBackend(const runtime::DdsConfig& dds);
  ~LockstepBackend() override;
  double Now() override;
  // Throws std::runtime_error when no tick of simulated time arrives for 10 s (stack stalled).
  void Wait() override;
  void Collect(Inbox& in) override;
  void Send(const msg::ModeCommand& c) override;
  void Send(const msg::PoseSetpoint& s) override;
  void Send(const msg::EndEffectorTarget& t) override;
  void Send(const msg::TeleopCommand& t) override;
  bool SupervisorMatched() override;
  bool simulated_time() const override { return true; }
  double WallSinceFirstTick() override;
  // The script is done: ticks stop waiting for it (the stack keeps stepping until stopped).
  void Release();

 private:
  friend class MissionComponent;
  // What the script sends, published by the mission tick.
  struct Outbox {
    std::vector<msg::ModeCommand> cmds;
    std::vector<msg::PoseSetpoint> traj;
    std::vector<msg::EndEffectorTarget> ee;
    std::vector<msg::TeleopCommand> teleop;
  };
  // Called on the executor thread by the mission tick.
  void OnTick(double now_s, const Inbox& arrived, Outbox* out);

  std::mutex mu_;
  std::condition_variable cv_;
  bool script_turn_ = false, released_ = false;
  double now_s_ = 0.0;
  std::optional<std::chrono::steady_clock::time_point> first_tick_;
  Inbox pending_;
  Outbox out_;
  MissionComponent* mission_ = nullptr;
  std::unique_ptr<runtime::Host> host_;
};

}  // namespace delta::tools
