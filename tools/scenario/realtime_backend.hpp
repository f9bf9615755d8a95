#pragma once
// Real-time backend: DDS readers and writers of this process, polled every 10 ms of wall time.
#include <chrono>

#include "scenario/session_backend.hpp"

namespace delta::tools {

class RealtimeBackend final : public SessionBackend {
 public:
  explicit RealtimeBackend(const runtime::DdsConfig& dds);
  double Now() override { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  void Wait() override;
  void Collect(Inbox& in) override;
  void Send(const msg::ModeCommand& c) override { cmd_.Write(c); }
  void Send(const msg::PoseSetpoint& s) override { trajectory_.Write(s); }
  void Send(const msg::EndEffectorTarget& t) override { ee_.Write(t); }
  void Send(const msg::TeleopCommand& t) override { teleop_.Write(t); }
  bool SupervisorMatched() override { return cmd_.matched() > 0; }
  bool simulated_time() const override { return false; }
  double WallSinceFirstTick() override { return Now(); }

 private:
  runtime::Participant participant_;
  runtime::Writer<msg::ModeCommand> cmd_;
  runtime::Writer<msg::PoseSetpoint> trajectory_;
  runtime::Writer<msg::EndEffectorTarget> ee_;
  runtime::Writer<msg::TeleopCommand> teleop_;
  runtime::Reader<msg::ModeState> mode_;
  runtime::Reader<msg::IkStatus> ik_;
  runtime::Reader<msg::BoardStatus> status_;
  runtime::Reader<msg::RobotState> state_;
  runtime::Reader<msg::ActuatorCommand> board_, flight_;
  runtime::Reader<msg::AllocatorDiagnostics> diag_, ground_diag_;
  runtime::Reader<msg::MocapPose> mocap_;
  runtime::Reader<msg::PropState> props_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace delta::tools
